#pragma once
// What the kinematic diagram draws, worked out before anything is painted: the link frames
// (FK), the chain of DH segments, the frames grouped by shared origin, the glyph sizes, the
// joint cylinders and the base plate; and the layout that fits all of it on the page.
// Internal to src/viz.
#include <array>
#include <vector>

#include "pickplace/core/types.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/robot/robot_model.hpp"
#include "pickplace/viz/diagram.hpp"

namespace pickplace::detail {

/// A DH length drawn as part of the link: a along x, d along z.
struct DhSegment {
  Vector3 from, to;
  char kind;  ///< 'a' or 'd'
  int index;  ///< the DH subscript
  double value;
};

struct DhChain {
  std::vector<Vector3> points;  ///< frame 0 origin ... flange origin, through the DH corners
  std::vector<DhSegment> segments;
};

/// Frames whose origins coincide share one label and get shorter axes, so both stay visible.
struct FrameGroup {
  std::vector<int> members;  ///< 0..7 (7 = TCP)
  Vector3 origin;
};

/// Sizes in the world, all from the arm's characteristic length (the sum of the DH lengths).
struct GlyphSizes {
  double size = 1;                      ///< m
  double axis_length = 0;               ///< frame axes [m]
  double cyl_radius = 0, cyl_half = 0;  ///< joint cylinders: radius, half length [m]
  double plate = 0;                     ///< half width of the base plate [m]
};

struct DiagramScene {
  LinkFrames frames;
  DhChain chain;
  GlyphSizes glyphs;
  std::vector<FrameGroup> groups;
  /// On each joint axis, at the DH point unless a later joint's cylinder sits there too.
  std::array<Vector3, kDof> cyl_centre;
  std::array<Vector3, 4> plate_corners;  ///< the base plate in frame 0's x-y plane
  bool modified = false;                 ///< DH convention

  /// How much shorter frame k's axes are drawn (1 for the first frame at an origin).
  double axisFactor(int k) const;
};

DiagramScene diagramScene(const RobotModel& model, const JointVector& q);

/// Scale and origin that fit the scene (frames, axes, cylinders, plate) into the drawing area
/// left free by the title, the legend and the DH table.
DiagramLayout fitLayout(const DiagramScene& scene, const DiagramOptions& options);

}  // namespace pickplace::detail
