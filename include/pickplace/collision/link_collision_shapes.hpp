#pragma once
// The adapter from a URDF's collision geometry (RobotSpec::links[].collision) to the arm's
// collision model: per link (ArmPiece::link numbering: 0 the base, k the body joint k moves) its
// boxes, cylinders and spheres placed on the chain frame the link is rigid in; a mesh as the box
// around its vertices (read with assimp: STL, DAE, OBJ, ...; scaled, in the mesh's frame). A link
// all of whose collision elements convert is covered: the checker uses these shapes for it
// instead of its capsules (the tool piece from the flange to the TCP stays). DH robots, links
// without collision elements and links with a mesh that cannot be read keep their capsules.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "pickplace/core/types.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace {

struct LinkCollisionShape {
  enum class Kind : std::uint8_t { Box, Cylinder, Sphere };
  Kind kind = Kind::Box;
  int link = 0;                           ///< 0 base, 1..6: the body joint `link` moves
  Pose X_frame_shape = Pose::Identity();  ///< the shape's centre on LinkFrames::X_W[link]
  Vector3 size = Vector3::Zero();         ///< m: box edges
  double radius = 0;                      ///< m: cylinder, sphere
  double length = 0;                      ///< m: cylinder, along its z axis
};

struct LinkCollisionShapes {
  std::vector<LinkCollisionShape> shapes;
  std::array<bool, kDof + 1> covered{};  ///< link k's capsules are replaced by its shapes
  /// One sentence per collision mesh that could not be read (its link keeps its capsules).
  std::vector<std::string> warnings;
};

/// The robot's URDF collision shapes (none for a DH robot).
LinkCollisionShapes linkCollisionShapes(const RobotModel& robot);

/// The shape's pose in the world at `frames` (computeLinkFrames).
inline Pose shapeInWorld(const LinkFrames& frames, const LinkCollisionShape& shape) {
  return frames.X_W[static_cast<size_t>(shape.link)] * shape.X_frame_shape;
}

}  // namespace pickplace
