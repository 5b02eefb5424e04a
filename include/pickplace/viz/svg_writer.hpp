#pragma once
// A small SVG 1.1 writer: shapes, groups and text with every attribute value and text node
// escaped. Coordinates are SVG user units (px), y pointing down. It only builds a string; the
// caller decides where it goes (formats/atomic_file.hpp writes it).
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "pickplace/core/text.hpp"  // escapeXml

namespace pickplace {

struct SvgPoint {
  double x = 0;
  double y = 0;
};

/// Attributes in the order given, e.g. {{"stroke", "#d62728"}, {"class", "axis-x"}}.
using SvgAttrs = std::vector<std::pair<std::string, std::string>>;

/// A number as SVG writes it: fixed, `decimals` places, trailing zeros and "-0" removed.
std::string svgNumber(double value, int decimals = 2);

class SvgWriter {
 public:
  /// width x height px; `title` becomes the document's <title> (what screen readers announce).
  SvgWriter(double width, double height, std::string_view title);

  double width() const { return width_; }
  double height() const { return height_; }

  /// A <style> block; CSS text is escaped like a text node.
  void style(std::string_view css);
  /// <defs>: the calls between beginDefs and endDefs define markers, gradients, ...
  void beginDefs();
  void endDefs();
  void beginGroup(const SvgAttrs& attrs = {});
  void endGroup();

  void line(SvgPoint a, SvgPoint b, const SvgAttrs& attrs = {});
  void polyline(std::span<const SvgPoint> points, const SvgAttrs& attrs = {});
  void polygon(std::span<const SvgPoint> points, const SvgAttrs& attrs = {});
  void circle(SvgPoint centre, double radius, const SvgAttrs& attrs = {});
  void ellipse(SvgPoint centre, double rx, double ry, double rotation_deg,
               const SvgAttrs& attrs = {});
  void rect(SvgPoint corner, double w, double h, const SvgAttrs& attrs = {});
  void path(std::string_view d, const SvgAttrs& attrs = {});
  /// Text at the anchor point; `text` is plain (escaped here).
  void text(SvgPoint at, std::string_view text, const SvgAttrs& attrs = {});
  /// <title> tooltip inside the current group.
  void tooltip(std::string_view text);

  /// The document; closes any group still open.
  std::string str() const;

 private:
  void open(std::string_view tag, const SvgAttrs& fixed, const SvgAttrs& attrs, bool self_close);
  void indent();

  double width_, height_;
  std::string body_;
  int depth_ = 1;
  std::vector<std::string> open_tags_;
};

}  // namespace pickplace
