#pragma once
// The painters of the kinematic diagram, each one layer of the picture in the order
// kinematicDiagram (diagram.cpp) calls them: the title, the base plate, the links, the joint
// axes, the DH dimensions, the frames and their labels, the joint labels, the legend, the DH
// table. Each writes one SVG group. Internal to src/viz.
#include <string>

#include <Eigen/Core>

#include "pickplace/core/types.hpp"
#include "pickplace/robot/robot_model.hpp"
#include "pickplace/viz/diagram.hpp"
#include "pickplace/viz/svg_writer.hpp"
#include "viz/diagram_scene.hpp"

namespace pickplace::detail {

using Vec2 = Eigen::Vector2d;

inline SvgPoint pt(const Vec2& v) {
  return {v.x(), v.y()};
}

/// The SVG being written and where the world lands on it, with the glyphs every layer uses.
class Painter {
 public:
  Painter(SvgWriter& writer, const DiagramLayout& page) : svg(writer), layout(page) {}

  Vec2 at(const Vector3& p_W) const { return layout.toSvg(p_W); }
  /// A world direction as an svg vector of length scale * |projected direction|.
  Vec2 dir(const Vector3& d_W) const {
    const Vec2 uv = layout.projection.project(d_W);
    return {layout.scale * uv.x(), -layout.scale * uv.y()};
  }
  /// A line with an arrow head (none when shorter than 6 px).
  void arrow(const Vec2& from, const Vec2& to, const char* colour, const std::string& cls,
             double width);
  /// The engineering symbols for an axis along the line of sight: dot = toward the viewer.
  void endOnSymbol(const Vec2& c, bool toward, const char* colour, double r);

  SvgWriter& svg;
  const DiagramLayout& layout;
};

void paintTitle(Painter& p, const RobotModel& model, const JointVector& q, bool modified,
                const std::string& title);
void paintBase(Painter& p, const DiagramScene& scene);
void paintLinks(Painter& p, const DiagramScene& scene);
void paintJointAxes(Painter& p, const RobotModel& model, const DiagramScene& scene);
void paintDimensions(Painter& p, const DiagramScene& scene);
void paintFrames(Painter& p, const DiagramScene& scene);
void paintFrameLabels(Painter& p, const DiagramScene& scene);
void paintJointLabels(Painter& p, const DiagramScene& scene);
void paintLegend(Painter& p, const DiagramOptions& options);
void paintDhTable(Painter& p, const RobotModel& model, const JointVector& q,
                  const DiagramScene& scene, const DiagramOptions& options);

}  // namespace pickplace::detail
