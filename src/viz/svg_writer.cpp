#include "pickplace/viz/svg_writer.hpp"

#include <fmt/format.h>

#include <cmath>

namespace pickplace {

std::string svgNumber(double value, int decimals) {
  if (!std::isfinite(value)) return "0";
  std::string s = fmt::format("{:.{}f}", value, decimals);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

SvgWriter::SvgWriter(double width, double height, std::string_view title)
    : width_(width), height_(height) {
  body_ += fmt::format("  <title>{}</title>\n", escapeXml(title));
}

void SvgWriter::indent() {
  body_.append(static_cast<size_t>(2 * depth_), ' ');
}

void SvgWriter::open(std::string_view tag, const SvgAttrs& fixed, const SvgAttrs& attrs,
                     bool self_close) {
  indent();
  body_ += '<';
  body_ += tag;
  for (const auto* list : {&fixed, &attrs}) {
    for (const auto& [name, value] : *list) {
      body_ += fmt::format(" {}=\"{}\"", name, escapeXml(value));
    }
  }
  body_ += self_close ? "/>\n" : ">";
}

void SvgWriter::style(std::string_view css) {
  indent();
  body_ += fmt::format("<style>{}</style>\n", escapeXml(css));
}

void SvgWriter::beginDefs() {
  indent();
  body_ += "<defs>\n";
  open_tags_.emplace_back("defs");
  ++depth_;
}

void SvgWriter::endDefs() {
  endGroup();
}

void SvgWriter::beginGroup(const SvgAttrs& attrs) {
  open("g", {}, attrs, false);
  body_ += '\n';
  open_tags_.emplace_back("g");
  ++depth_;
}

void SvgWriter::endGroup() {
  if (open_tags_.empty()) return;
  --depth_;
  indent();
  body_ += fmt::format("</{}>\n", open_tags_.back());
  open_tags_.pop_back();
}

void SvgWriter::line(SvgPoint a, SvgPoint b, const SvgAttrs& attrs) {
  open("line",
       {{"x1", svgNumber(a.x)},
        {"y1", svgNumber(a.y)},
        {"x2", svgNumber(b.x)},
        {"y2", svgNumber(b.y)}},
       attrs, true);
}

namespace {
std::string pointList(std::span<const SvgPoint> points) {
  std::string s;
  for (const SvgPoint& p : points) {
    if (!s.empty()) s += ' ';
    s += svgNumber(p.x) + "," + svgNumber(p.y);
  }
  return s;
}
}  // namespace

void SvgWriter::polyline(std::span<const SvgPoint> points, const SvgAttrs& attrs) {
  open("polyline", {{"points", pointList(points)}}, attrs, true);
}

void SvgWriter::polygon(std::span<const SvgPoint> points, const SvgAttrs& attrs) {
  open("polygon", {{"points", pointList(points)}}, attrs, true);
}

void SvgWriter::circle(SvgPoint centre, double radius, const SvgAttrs& attrs) {
  open("circle",
       {{"cx", svgNumber(centre.x)}, {"cy", svgNumber(centre.y)}, {"r", svgNumber(radius)}}, attrs,
       true);
}

void SvgWriter::ellipse(SvgPoint centre, double rx, double ry, double rotation_deg,
                        const SvgAttrs& attrs) {
  open("ellipse",
       {{"cx", svgNumber(centre.x)},
        {"cy", svgNumber(centre.y)},
        {"rx", svgNumber(rx)},
        {"ry", svgNumber(ry)},
        {"transform", fmt::format("rotate({} {} {})", svgNumber(rotation_deg), svgNumber(centre.x),
                                  svgNumber(centre.y))}},
       attrs, true);
}

void SvgWriter::rect(SvgPoint corner, double w, double h, const SvgAttrs& attrs) {
  open("rect",
       {{"x", svgNumber(corner.x)},
        {"y", svgNumber(corner.y)},
        {"width", svgNumber(w)},
        {"height", svgNumber(h)}},
       attrs, true);
}

void SvgWriter::path(std::string_view d, const SvgAttrs& attrs) {
  open("path", {{"d", std::string(d)}}, attrs, true);
}

void SvgWriter::text(SvgPoint at, std::string_view text, const SvgAttrs& attrs) {
  open("text", {{"x", svgNumber(at.x)}, {"y", svgNumber(at.y)}}, attrs, false);
  body_ += escapeXml(text);
  body_ += "</text>\n";
}

void SvgWriter::tooltip(std::string_view text) {
  indent();
  body_ += fmt::format("<title>{}</title>\n", escapeXml(text));
}

std::string SvgWriter::str() const {
  std::string out = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" "
      "viewBox=\"0 0 {0} {1}\">\n",
      svgNumber(width_), svgNumber(height_));
  out += body_;
  for (auto it = open_tags_.rbegin(); it != open_tags_.rend(); ++it) {
    out += fmt::format("</{}>\n", *it);
  }
  out += "</svg>\n";
  return out;
}

}  // namespace pickplace
