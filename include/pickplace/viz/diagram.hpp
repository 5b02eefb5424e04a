#pragma once
// The kinematic structure diagram of a robot model at a configuration, as SVG: links drawn
// along the DH segments (a along x, d along z), joint axes as short cylinders, every DH frame's
// x, y and z axes (RGB = XYZ) with its label {0}..{6} and the TCP, the a and d lengths as
// dimension annotations, and an inset with the DH table. Everything is computed from the model
// and linkFrames(), so the picture cannot drift from the kinematics.
//
// Views are orthographic (world z up), the studio's (docs/studio.md): one definition everywhere.
//   front  the camera on the +x axis looking at the base (along -x): y to the right, z up
//   side   the camera on the -y axis (looking along +y): x to the right, z up (the arm's plane
//          at q1 = 0, as in the report)
//   top    the camera above (looking along -z): x to the right, y up
//   iso    isometric, the eye on the (1, -1, 1) diagonal: z up, x to the lower right
#include <Eigen/Core>
#include <string>
#include <string_view>

#include "pickplace/core/error.hpp"
#include "pickplace/core/types.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace {

enum class DiagramView { Iso, Front, Side, Top };

/// "iso" | "front" | "side" | "top".
Result<DiagramView> parseDiagramView(std::string_view text);
std::string_view diagramViewName(DiagramView view);

/// An orthographic view: world point p -> (right . p, up . p); `toward_viewer` completes the
/// right-handed triad (right x up = toward_viewer).
struct ViewProjection {
  Vector3 right;
  Vector3 up;
  Vector3 toward_viewer;

  static ViewProjection of(DiagramView view);
  Eigen::Vector2d project(const Vector3& p_W) const { return {right.dot(p_W), up.dot(p_W)}; }
};

/// Where the world lands on the page: svg = origin_px + scale * (u, -v), (u, v) = project(p).
struct DiagramLayout {
  ViewProjection projection;
  double scale = 1;                                     ///< px per metre
  Eigen::Vector2d origin_px = Eigen::Vector2d::Zero();  ///< svg position of the world origin

  Eigen::Vector2d toSvg(const Vector3& p_W) const {
    const Eigen::Vector2d uv = projection.project(p_W);
    return {origin_px.x() + scale * uv.x(), origin_px.y() - scale * uv.y()};
  }
};

struct DiagramOptions {
  DiagramView view = DiagramView::Iso;
  double width = 1000;  ///< px
  double height = 720;  ///< px
  bool dh_table = true;
  std::string title;  ///< empty: "<robot> - kinematic structure (<view> view)"
};

struct Diagram {
  std::string svg;
  DiagramLayout layout;
};

/// The diagram at joint values q [rad]. Lengths are annotated in mm, angles in degrees.
/// @throws nothing; q outside the joint limits is drawn and marked in the subtitle.
Diagram kinematicDiagram(const RobotModel& model, const JointVector& q,
                         const DiagramOptions& options = {});

}  // namespace pickplace
