// The arm itself in the kinematic diagram: the base plate, the links along the DH segments,
// the joint axes as short cylinders, and the joint names.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "pickplace/core/units.hpp"
#include "viz/diagram_painters.hpp"
#include "viz/diagram_style.hpp"

namespace pickplace::detail {

void paintBase(Painter& p, const DiagramScene& scene) {
  // The base plate in the x-y plane of frame 0.
  p.svg.beginGroup({{"id", "base"}});
  std::array<SvgPoint, 4> plate_px;
  for (size_t i = 0; i < 4; ++i) plate_px[i] = pt(p.at(scene.plate_corners[i]));
  p.svg.polygon(plate_px, {{"fill", "#eceff1"}, {"stroke", "#90a4ae"}, {"stroke-width", "1.2"}});
  p.svg.endGroup();
}

void paintLinks(Painter& p, const DiagramScene& scene) {
  // The DH segments, then the tool offset dashed.
  const LinkFrames& frames = scene.frames;
  p.svg.beginGroup({{"id", "links"}});
  std::vector<SvgPoint> line;
  for (const Vector3& point : scene.chain.points) line.push_back(pt(p.at(point)));
  p.svg.polyline(line, {{"class", "link"},
                        {"fill", "none"},
                        {"stroke", kLinkColour},
                        {"stroke-width", "6"},
                        {"stroke-opacity", "0.8"},
                        {"stroke-linejoin", "round"},
                        {"stroke-linecap", "round"}});
  if ((frames.tcp().translation() - frames.flange().translation()).norm() > 1e-9) {
    p.svg.line(pt(p.at(frames.flange().translation())), pt(p.at(frames.tcp().translation())),
               {{"class", "tool"},
                {"stroke", kLinkColour},
                {"stroke-width", "3"},
                {"stroke-dasharray", "6 4"}});
  }
  p.svg.endGroup();
}

void paintJointAxes(Painter& p, const RobotModel& model, const DiagramScene& scene) {
  // A centre line and a short cylinder per joint (orthographic outline: a band between two
  // elliptical caps whose minor radius is the axis' component along the line of sight).
  const ViewProjection& view = p.layout.projection;
  const double scale = p.layout.scale;
  for (int j = 0; j < kDof; ++j) {
    const auto k = static_cast<size_t>(j);
    const Vector3& u = scene.frames.axis_direction[k];
    const Vec2 c = p.at(scene.cyl_centre[k]);
    const Vec2 s = p.dir(u);  // length scale * sin(angle to the line of sight)
    const double along = view.toward_viewer.dot(u);
    const double R = scene.glyphs.cyl_radius * scale, h = scene.glyphs.cyl_half;
    p.svg.beginGroup({{"id", fmt::format("joint-{}", j + 1)}, {"class", "joint"}});
    p.svg.tooltip(fmt::format("joint {} axis ({})", j + 1, model.joint(j).name));
    p.svg.line(pt(c - 1.7 * h * s), pt(c + 1.7 * h * s),
               {{"stroke", "#78909c"}, {"stroke-width", "1"}, {"stroke-dasharray", "8 3 2 3"}});
    const Vec2 n = s.norm() > 1e-9 * scale ? Vec2(-s.y(), s.x()).normalized() : Vec2(1, 0);
    const Vec2 e_neg = c - h * s, e_pos = c + h * s;
    const double rotation = std::atan2(n.y(), n.x()) * kRadToDeg;
    const double ry = std::max(R * std::abs(along), 0.01);
    const Vec2 back = along >= 0 ? e_neg : e_pos, front = along >= 0 ? e_pos : e_neg;
    const SvgAttrs body = {{"fill", "#cfd8dc"},
                           {"stroke", "#607d8b"},
                           {"stroke-width", "1.2"},
                           {"fill-opacity", "0.9"}};
    p.svg.ellipse(pt(back), R, ry, rotation, body);
    const std::array<SvgPoint, 4> band = {pt(e_neg + R * n), pt(e_pos + R * n), pt(e_pos - R * n),
                                          pt(e_neg - R * n)};
    p.svg.polygon(band, {{"fill", "#cfd8dc"}, {"stroke", "none"}, {"fill-opacity", "0.9"}});
    p.svg.line(pt(e_neg + R * n), pt(e_pos + R * n),
               {{"stroke", "#607d8b"}, {"stroke-width", "1.2"}});
    p.svg.line(pt(e_neg - R * n), pt(e_pos - R * n),
               {{"stroke", "#607d8b"}, {"stroke-width", "1.2"}});
    p.svg.ellipse(pt(front), R, ry, rotation,
                  {{"fill", "#b0bec5"}, {"stroke", "#607d8b"}, {"stroke-width", "1.2"}});
    p.svg.endGroup();
  }
}

void paintJointLabels(Painter& p, const DiagramScene& scene) {
  // Joint names at the negative end of each cylinder (the z arrow leaves the positive one).
  const double scale = p.layout.scale;
  p.svg.beginGroup({{"id", "joint-labels"}});
  for (int j = 0; j < kDof; ++j) {
    const auto k = static_cast<size_t>(j);
    const Vec2 c = p.at(scene.cyl_centre[k]);
    const Vec2 s = p.dir(scene.frames.axis_direction[k]);
    Vec2 at = s.norm() > 0.3 * scale ? Vec2(c - (1.95 * scene.glyphs.cyl_half) * s)
                                     : Vec2(c + Vec2(scene.glyphs.cyl_radius * scale + 10, 12));
    p.svg.text(
        pt(at), fmt::format("J{}", j + 1),
        {{"font-size", "11.5"}, {"fill", "#546e7a"}, {"text-anchor", "middle"}, {"dy", "0.35em"}});
  }
  p.svg.endGroup();
}

}  // namespace pickplace::detail
