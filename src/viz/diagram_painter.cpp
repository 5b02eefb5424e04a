// The glyphs every layer of the kinematic diagram uses (diagram_painters.hpp).
#include <algorithm>
#include <array>

#include "viz/diagram_painters.hpp"

namespace pickplace::detail {

void Painter::arrow(const Vec2& from, const Vec2& to, const char* colour, const std::string& cls,
                    double width) {
  svg.line(pt(from), pt(to),
           {{"class", cls},
            {"stroke", colour},
            {"stroke-width", svgNumber(width)},
            {"stroke-linecap", "round"}});
  const Vec2 v = to - from;
  const double len = v.norm();
  if (len < 6) return;
  const Vec2 u = v / len;
  const Vec2 n(-u.y(), u.x());
  const double head = std::min(10.0, 0.4 * len), half = 0.42 * head;
  const std::array<SvgPoint, 3> tri = {pt(to), pt(to - head * u + half * n),
                                       pt(to - head * u - half * n)};
  svg.polygon(tri, {{"fill", colour}});
}

void Painter::endOnSymbol(const Vec2& c, bool toward, const char* colour, double r) {
  svg.circle(pt(c), r,
             {{"fill", "white"}, {"stroke", colour}, {"stroke-width", "1.6"}, {"class", "endon"}});
  if (toward) {
    svg.circle(pt(c), 0.32 * r, {{"fill", colour}});
  } else {
    const double e = 0.62 * r;
    svg.line(pt(c + Vec2(-e, -e)), pt(c + Vec2(e, e)),
             {{"stroke", colour}, {"stroke-width", "1.4"}});
    svg.line(pt(c + Vec2(-e, e)), pt(c + Vec2(e, -e)),
             {{"stroke", colour}, {"stroke-width", "1.4"}});
  }
}

}  // namespace pickplace::detail
