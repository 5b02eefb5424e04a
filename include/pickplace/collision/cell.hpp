#pragma once
// The cell as the collision checks see it: the table top, the objects (boxes with a grasp frame,
// picked and placed), the fixed obstacles (boxes, cylinders, spheres, meshes that are never
// picked) and the tool's own geometry on the flange. The task model (program/task.hpp) holds
// them; the collision model (collision/arm_collision.hpp, collision/checker.hpp) and the planner
// read them. SI units: m, rad.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pickplace/core/types.hpp"

namespace pickplace {

/// A box-shaped object. Its pose is the pose of its grasp frame G: the centre of its top face,
/// z pointing down into it; the box spans x in [-size.x/2, size.x/2], y likewise, z in
/// [0, size.z] of G.
struct ObjectSpec {
  std::string name;
  Vector3 size = Vector3::Constant(0.02);  ///< m
  Pose X_WG = Pose::Identity();            ///< grasp frame in the world
  std::string group;                       ///< the pattern it came from, or empty
};

/// The box corners of an object whose grasp frame is at X_WG (8 points in the world).
std::array<Vector3, 8> boxCorners(const ObjectSpec& object, const Pose& X_WG);

/// The object the tool is lined up to grip (or has just let go of): the TCP on its grasp
/// frame's z axis within `attach_distance` [m], the tool within `attach_angle` [rad] of it,
/// above its top face or at most attach_distance into it; the nearest if several, -1 for none.
/// The flange end comes down onto that face, so it does not count as an obstacle for it.
/// `X_WG[i]`: where object i is now.
int linedUpObject(const std::vector<Pose>& X_WG, const Pose& X_WT, double attach_distance,
                  double attach_angle);

/// A triangle mesh in its own frame (an STL as read), m.
struct TriangleMesh {
  std::vector<Vector3> vertices;
  std::vector<std::array<int, 3>> triangles;  ///< indices into vertices
};

/// A fixed obstacle: never picked, an obstacle to the arm, the tool and the held object.
/// X_WO is its frame O in the world: for a box and a cylinder the centre of the bottom face
/// (z up the height), for a sphere its centre, for a mesh the mesh's own origin.
struct Obstacle {
  enum class Shape : std::uint8_t { Box, Cylinder, Sphere, Mesh };
  std::string name;
  Shape shape = Shape::Box;
  Vector3 size = Vector3::Zero();  ///< box: x, y, height [m]
  double radius = 0;               ///< cylinder, sphere [m]
  double height = 0;               ///< cylinder [m]
  TriangleMesh mesh;               ///< mesh, in O [m]
  std::string mesh_file;           ///< mesh: the file it was read from, as written
  Pose X_WO = Pose::Identity();
  std::string color;  ///< as written ("#8899aa", "grey"), empty: the viewer's default
};

/// "box" | "cylinder" | "sphere" | "mesh".
const char* obstacleShapeName(Obstacle::Shape shape);

/// The centre of an obstacle's volume in the world (its frame O moved up half the height for a
/// box and a cylinder; O itself for a sphere and a mesh).
Pose obstacleCentre(const Obstacle& obstacle);

/// One solid of the tool, rigid on the flange F: a box (size x, y, z about its centre) or a
/// cylinder (radius, height along its z about its centre). A finger moves with the gripper:
/// at `X_FS` when the gripper is closed, `open_offset` (in F) further when it is open, linearly
/// in between (0 open .. 1 closed, as the gripper timeline says).
struct ToolShape {
  enum class Shape : std::uint8_t { Box, Cylinder };
  std::string name;  ///< "finger_left", or "tool shape 2" when the file gives none
  Shape shape = Shape::Box;
  Vector3 size = Vector3::Zero();         ///< box [m]
  double radius = 0;                      ///< cylinder [m]
  double height = 0;                      ///< cylinder [m]
  Pose X_FS = Pose::Identity();           ///< its centre in the flange frame, gripper closed
  Vector3 open_offset = Vector3::Zero();  ///< m in F, added when the gripper is fully open
  /// Its centre in the flange frame with the gripper `closed` (0 open .. 1 closed).
  Pose at(double closed) const {
    Pose X = X_FS;
    X.translation() += (1 - closed) * open_offset;
    return X;
  }
};

/// The tool's solids; empty: no tool geometry (the TCP piece of the arm model only).
struct ToolGeometry {
  std::vector<ToolShape> shapes;
};

/// Everything fixed or resting in the cell, in the world.
struct Cell {
  std::optional<double> table_z;    ///< table top [m]; nullopt: no table
  std::vector<ObjectSpec> objects;  ///< where they rest (X_WG)
  std::vector<Obstacle> obstacles;  ///< fixed
};

}  // namespace pickplace
