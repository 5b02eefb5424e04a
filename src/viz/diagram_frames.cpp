// Every DH frame and the TCP in the kinematic diagram: origin dot and x, y, z arrows (RGB), a
// frame sharing its origin with an earlier one drawn shorter, and one label per origin placed
// where no line leaves it.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "pickplace/core/units.hpp"
#include "viz/diagram_painters.hpp"
#include "viz/diagram_style.hpp"

namespace pickplace::detail {
namespace {

double angleBetween(const Vec2& a, const Vec2& b) {
  const double c = a.normalized().dot(b.normalized());
  return std::acos(std::clamp(c, -1.0, 1.0));
}

/// The direction (one of 16) farthest in angle from every ray already drawn at a point.
Vec2 freeDirection(const std::vector<Vec2>& rays, const Vec2& preferred) {
  Vec2 best = preferred.normalized();
  double best_score = -1;
  for (int i = 0; i < 16; ++i) {
    const double a = 2 * kPi * i / 16.0;
    const Vec2 d(std::cos(a), std::sin(a));
    double score = kPi;
    for (const Vec2& r : rays) {
      if (r.norm() > 1e-9) score = std::min(score, angleBetween(d, r));
    }
    score += 0.05 * d.dot(preferred.normalized());  // ties go to the preferred side
    if (score > best_score) {
      best_score = score;
      best = d;
    }
  }
  return best;
}

/// The lines that leave a group's origin on the page: its frames' axes and the links.
std::vector<Vec2> raysAt(const Painter& p, const DiagramScene& scene, const FrameGroup& g,
                         const Vec2& o) {
  std::vector<Vec2> rays;
  for (int k : g.members) {
    const Pose& X = scene.frames.X_W[static_cast<size_t>(k)];
    for (int c = 0; c < 3; ++c) rays.push_back(p.dir(X.linear().col(c)));
  }
  const std::vector<Vector3>& points = scene.chain.points;
  for (size_t i = 0; i < points.size(); ++i) {
    if ((points[i] - g.origin).norm() > 1e-6 * scene.glyphs.size) continue;
    if (i > 0) rays.push_back(p.at(points[i - 1]) - o);
    if (i + 1 < points.size()) rays.push_back(p.at(points[i + 1]) - o);
  }
  return rays;
}

}  // namespace

void paintFrames(Painter& p, const DiagramScene& scene) {
  const ViewProjection& view = p.layout.projection;
  for (int k = 0; k < kDof + 2; ++k) {
    const Pose& X = scene.frames.X_W[static_cast<size_t>(k)];
    const Vec2 o = p.at(X.translation());
    const double length = scene.axisFactor(k) * scene.glyphs.axis_length;
    p.svg.beginGroup({{"id", k == kDof + 1 ? std::string("frame-tcp") : fmt::format("frame-{}", k)},
                      {"class", "frame"}});
    p.svg.tooltip(fmt::format("frame {}: origin ({}, {}, {}) mm", frameName(k),
                              mm(X.translation().x()), mm(X.translation().y()),
                              mm(X.translation().z())));
    p.svg.circle(pt(o), 3.2, {{"class", "origin"}, {"fill", "#212121"}});
    for (int c = 0; c < 3; ++c) {
      const Vector3 axis = X.linear().col(c);
      const Vec2 tip = o + length * p.dir(axis);
      const auto ci = static_cast<size_t>(c);
      p.arrow(o, tip, kAxisColour[ci], fmt::format("axis-{}", kAxisName[ci]), c == 1 ? 1.6 : 2.4);
      if ((tip - o).norm() < 6) {
        // Offset the symbol so coincident origins stay readable.
        p.endOnSymbol(o + Vec2(9.0 * (c - 1), 9), view.toward_viewer.dot(axis) > 0, kAxisColour[ci],
                      4.5);
      }
    }
    p.svg.endGroup();
  }
}

void paintFrameLabels(Painter& p, const DiagramScene& scene) {
  p.svg.beginGroup({{"id", "frame-labels"}});
  for (const FrameGroup& g : scene.groups) {
    const Vec2 o = p.at(g.origin);
    const std::vector<Vec2> rays = raysAt(p, scene, g, o);
    std::string label;
    for (int k : g.members) {
      if (!label.empty()) label.append(" ");
      label.append(frameName(k));
    }
    const Vec2 d = freeDirection(rays, Vec2(-1, -1));
    const double half_width = 3.9 * static_cast<double>(label.size());
    const Vec2 at = o + 15 * d + Vec2(d.x() * half_width, 0);
    p.svg.text(pt(at), label,
               {{"class", "frame-label"},
                {"font-size", "14"},
                {"font-weight", "bold"},
                {"text-anchor", "middle"},
                {"dy", "0.35em"}});
  }
  p.svg.endGroup();
}

}  // namespace pickplace::detail
