// The kinematic diagram's scene and layout (diagram_scene.hpp).
#include "viz/diagram_scene.hpp"

#include <algorithm>
#include <cmath>

#include "viz/diagram_style.hpp"

namespace pickplace::detail {
namespace {

DhChain buildChain(const RobotModel& model, const LinkFrames& frames) {
  DhChain chain;
  chain.points.push_back(frames.X_W[0].translation());
  const bool modified = model.convention() == DhConvention::Modified;
  for (int r = 0; r < kDof; ++r) {
    const auto k = static_cast<size_t>(r);
    const Pose& prev = frames.X_W[k];
    const DhRow& dh = model.dh(r);
    const Vector3 start = prev.translation();
    const Vector3 end = frames.X_W[k + 1].translation();
    // Modified: o_i = o_{i-1} + a_{i-1} x_{i-1} + d_i z_i. Standard: o_i = o_{i-1} + d_i
    // z_{i-1} + a_i x_i. The corner between the two moves is `mid`.
    const Vector3 mid = modified ? Vector3(start + dh.a * prev.linear().col(0))
                                 : Vector3(start + dh.d * prev.linear().col(2));
    const DhSegment first =
        modified ? DhSegment{start, mid, 'a', r, dh.a} : DhSegment{start, mid, 'd', r + 1, dh.d};
    const DhSegment second =
        modified ? DhSegment{mid, end, 'd', r + 1, dh.d} : DhSegment{mid, end, 'a', r + 1, dh.a};
    for (const DhSegment& s : {first, second}) {
      if (std::abs(s.value) > 1e-9) chain.segments.push_back(s);
    }
    if ((mid - start).norm() > 1e-9) chain.points.push_back(mid);
    chain.points.push_back(end);
  }
  return chain;
}

std::vector<FrameGroup> groupFrames(const LinkFrames& frames, double tol) {
  std::vector<FrameGroup> groups;
  for (int k = 0; k < kDof + 2; ++k) {
    const Vector3 o = frames.X_W[static_cast<size_t>(k)].translation();
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const FrameGroup& g) { return (g.origin - o).norm() < tol; });
    if (it == groups.end()) {
      groups.push_back({{k}, o});
    } else {
      it->members.push_back(k);
    }
  }
  return groups;
}

GlyphSizes glyphSizes(const RobotModel& model) {
  GlyphSizes g;
  double size = (model.toolFrame().translation()).norm();
  for (int r = 0; r < kDof; ++r) size += std::abs(model.dh(r).a) + std::abs(model.dh(r).d);
  if (size < 1e-6) size = 1;
  g.size = size;
  g.axis_length = 0.085 * size;
  g.cyl_radius = 0.026 * size;
  g.cyl_half = 0.05 * size;
  g.plate = 0.12 * size;
  return g;
}

/// Axes that meet (as at a spherical wrist) would put two cylinders in one place: the earlier
/// one moves along its axis toward the base.
std::array<Vector3, kDof> cylinderCentres(const LinkFrames& frames, double cyl_half) {
  std::array<Vector3, kDof> centre = frames.axis_point;
  const Pose& X_W0 = frames.X_W[0];
  for (size_t j = 0; j < static_cast<size_t>(kDof); ++j) {
    for (size_t later = j + 1; later < static_cast<size_t>(kDof); ++later) {
      if ((centre[later] - centre[j]).norm() < 2 * cyl_half) {
        const Vector3& u = frames.axis_direction[j];
        const double toward_base = u.dot(X_W0.translation() - centre[j]) > 0 ? 1.0 : -1.0;
        centre[j] += toward_base * 2.4 * cyl_half * u;
        break;
      }
    }
  }
  return centre;
}

std::array<Vector3, 4> plateCorners(const Pose& X_W0, double plate) {
  std::array<Vector3, 4> corners;
  for (size_t i = 0; i < 4; ++i) {
    const double sx = (i == 0 || i == 3) ? -1 : 1, sy = i < 2 ? -1 : 1;
    corners[i] = X_W0 * Vector3(sx * plate, sy * plate, 0);
  }
  return corners;
}

/// Everything that must fit on the page.
std::vector<Vector3> extent(const DiagramScene& s) {
  std::vector<Vector3> points(s.chain.points.begin(), s.chain.points.end());
  points.push_back(s.frames.tcp().translation());
  for (int k = 0; k < kDof + 2; ++k) {
    const Pose& X = s.frames.X_W[static_cast<size_t>(k)];
    for (int c = 0; c < 3; ++c)
      points.push_back(X.translation() +
                       s.axisFactor(k) * s.glyphs.axis_length * X.linear().col(c));
  }
  for (size_t j = 0; j < static_cast<size_t>(kDof); ++j) {
    for (double f : {-1.7, 1.7})
      points.push_back(s.cyl_centre[j] + f * s.glyphs.cyl_half * s.frames.axis_direction[j]);
  }
  for (const Vector3& corner : s.plate_corners) points.push_back(corner);
  return points;
}

}  // namespace

double DiagramScene::axisFactor(int k) const {
  constexpr std::array<double, 4> kShrink = {1.0, 0.7, 0.5, 0.36};
  for (const FrameGroup& g : groups) {
    const auto it = std::find(g.members.begin(), g.members.end(), k);
    if (it != g.members.end()) {
      const auto n = static_cast<size_t>(it - g.members.begin());
      return kShrink[std::min(n, kShrink.size() - 1)];
    }
  }
  return 1.0;
}

DiagramScene diagramScene(const RobotModel& model, const JointVector& q) {
  DiagramScene s;
  s.frames = linkFrames(model, q);
  s.chain = buildChain(model, s.frames);
  s.modified = model.convention() == DhConvention::Modified;
  s.glyphs = glyphSizes(model);
  s.groups = groupFrames(s.frames, 1e-6 * s.glyphs.size);
  s.cyl_centre = cylinderCentres(s.frames, s.glyphs.cyl_half);
  s.plate_corners = plateCorners(s.frames.X_W[0], s.glyphs.plate);
  return s;
}

DiagramLayout fitLayout(const DiagramScene& scene, const DiagramOptions& options) {
  DiagramLayout layout;
  layout.projection = ViewProjection::of(options.view);
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const Vector3& p : extent(scene)) {
    const Eigen::Vector2d uv = layout.projection.project(p);
    lo = lo.cwiseMin(uv);
    hi = hi.cwiseMax(uv);
  }
  const double W = options.width, H = options.height;
  const double left = 24, right = W - 24 - (options.dh_table ? kTableWidth : 0);
  const double top = kTitleHeight + 18, bottom = H - kLegendHeight - 14;
  const Eigen::Vector2d span = (hi - lo).cwiseMax(Eigen::Vector2d(1e-9, 1e-9));
  const double scale = 0.9 * std::min((right - left) / span.x(), (bottom - top) / span.y());
  const Eigen::Vector2d centre_uv = 0.5 * (lo + hi);
  layout.scale = scale;
  layout.origin_px = Eigen::Vector2d(0.5 * (left + right) - scale * centre_uv.x(),
                                     0.5 * (top + bottom) + scale * centre_uv.y());
  return layout;
}

}  // namespace pickplace::detail
