// The DH lengths of the kinematic diagram as dimension annotations (a orange, d purple), offset
// to the side away from the drawing's centre; segments seen end-on are left to the DH table.
#include <fmt/format.h>

#include <array>
#include <cmath>
#include <string>
#include <utility>

#include "pickplace/core/units.hpp"
#include "viz/diagram_painters.hpp"
#include "viz/diagram_style.hpp"

namespace pickplace::detail {

void paintDimensions(Painter& p, const DiagramScene& scene) {
  const std::vector<Vector3>& points = scene.chain.points;
  Vec2 centroid = Vec2::Zero();
  for (const Vector3& point : points) centroid += p.at(point);
  centroid /= static_cast<double>(points.size());
  p.svg.beginGroup({{"id", "dimensions"}});
  for (const DhSegment& seg : scene.chain.segments) {
    const Vec2 a = p.at(seg.from), b = p.at(seg.to);
    const Vec2 v = b - a;
    const double len = v.norm();
    const std::string label =
        fmt::format("{}{} = {}", seg.kind, subscript(seg.index), mm(seg.value));
    const char* colour = seg.kind == 'a' ? kAColour : kDColour;
    if (len < 14) continue;  // seen end-on: the table carries the value
    const Vec2 u = v / len;
    Vec2 n(-u.y(), u.x());
    if (n.dot(0.5 * (a + b) - centroid) < 0) n = -n;
    const double off = 16;
    const Vec2 a2 = a + off * n, b2 = b + off * n;
    p.svg.beginGroup({{"class", fmt::format("dim dim-{}", seg.kind)}});
    p.svg.line(pt(a + 4 * n), pt(a + (off + 4) * n), {{"stroke", colour}, {"stroke-width", "0.8"}});
    p.svg.line(pt(b + 4 * n), pt(b + (off + 4) * n), {{"stroke", colour}, {"stroke-width", "0.8"}});
    p.svg.line(pt(a2), pt(b2), {{"stroke", colour}, {"stroke-width", "1"}});
    for (const auto& [tip, sign] : {std::pair{a2, 1.0}, std::pair{b2, -1.0}}) {
      const Vec2 w = sign * u;
      const std::array<SvgPoint, 3> tri = {pt(tip), pt(tip + 7 * w + 2.5 * n),
                                           pt(tip + 7 * w - 2.5 * n)};
      p.svg.polygon(tri, {{"fill", colour}});
    }
    const Vec2 label_at = 0.5 * (a2 + b2) + 9 * n;
    const double text_angle = std::atan2(u.y(), u.x()) * kRadToDeg;
    const double upright = text_angle > 90    ? text_angle - 180
                           : text_angle < -90 ? text_angle + 180
                                              : text_angle;
    p.svg.text(pt(label_at), label,
               {{"font-size", "12.5"},
                {"fill", colour},
                {"text-anchor", "middle"},
                {"dy", "0.35em"},
                {"transform", fmt::format("rotate({} {} {})", svgNumber(upright),
                                          svgNumber(label_at.x()), svgNumber(label_at.y()))}});
    p.svg.endGroup();
  }
  p.svg.endGroup();
}

}  // namespace pickplace::detail
