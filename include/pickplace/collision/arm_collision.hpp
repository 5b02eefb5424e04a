#pragma once
// The arm's collision model and its checks against the table and box-shaped objects, with FCL
// (the Flexible Collision Library, Debian libfcl-dev 0.7).
//
// The model is the chain the studio draws (web/src/scene.js, StudioScene.setArm): for every DH
// row the piece along a (x of one frame) and the piece along d (z of a joint axis), from the
// base frame's origin through every frame origin to the flange, then the tool from the flange
// to the TCP. A piece belongs to the link it is rigid in: link k is the body joint k moves,
// between joint axis k and joint axis k + 1 (modified DH: row k + 1; standard DH: row k);
// link 0 is the base up to joint 1's axis (modified DH only), the tool piece is link 6. A
// general chain (URDF) has one piece per joint, from joint frame i - 1 to joint i's origin
// (link i - 1), and joint 6's origin to the flange (link 6). A link the URDF gives collision
// shapes is checked with those instead (collision/link_collision_shapes.hpp; the tool stays).
// Pieces shorter than 1 um are dropped. Each piece is a capsule of the link's radius (the
// rounded ends cover the joints between pieces), except the last piece, which ends at the TCP
// with a flat face (a cylinder: the flange or the tool face touches the grasped object's top
// face), and the first piece at the base, flat on its mount (a cylinder).
//
// Radius: the joint's `link_radius` in the robot file, otherwise 3 % of the arm's reach
// (the sum of |a| + |d| over the DH rows), the radius the studio draws its links with; the tool
// piece 60 % of that (the studio's tool), or joint 6's link_radius. Link 0 takes joint 1's.
//
// Exclusions, so that normal use does not count:
// - the "flange end" (the last piece into the flange and the tool piece) is not checked against
//   the object being gripped or held (the TCP touches its top face);
// - the piece at the base is not checked against the table (it is the mount);
// - a contact counts as a hit only when it is deeper than the tolerance: `table_tolerance` for
//   the table, `object_tolerance` for objects (faces in contact do not count).
//
// The checks: against the table, the height of each piece's lowest point above the table top
// (exact, and so is its depth below it); against the obstacles, the objects and the arm itself,
// the closed forms of collision/convex_pair.hpp (capsules, spheres and boxes exactly, capsules
// against cylinders by a search along the segment, a cylinder apart from a box by its faces and
// edges) and FCL where none answers (a cylinder in contact with a box, two cylinders, meshes):
// fcl::distance and, in contact, FCL's signed distance (GJK + EPA). Cheap bounds first (bounding
// spheres, the piece's bounding box in the solid's frame): a pair they put farther than the cutoff
// can neither touch nor come closer, so only the near pairs are measured (docs/collision.md).
//
// Use (src/sim/simulator.cpp does this every step; the planner can do it every sample):
//   ArmCollisionChecker arm(task.robot, task.table_z, task.objects,
//                           {task.checks.table_clearance, task.checks.support_distance});
//   arm.setObjectPose(i, X_WG);  // whenever an object moves (held, released)
//   computeLinkFrames(task.robot, q, frames);
//   arm.check(frames, {.held = held, .gripped = lined_up}, result);  // result.hits, clearance
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pickplace/collision/cell.hpp"
#include "pickplace/core/types.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace {

/// One piece of the arm's collision model.
struct ArmPiece {
  enum class Shape : std::uint8_t { Capsule, Cylinder };
  int link = 0;          ///< 0 base, 1..6: the body joint `link` moves
  int from = 0, to = 0;  ///< indices into ArmCollisionModel::points
  double radius = 0;     ///< m
  double length = 0;     ///< m, constant: the links are rigid
  Shape shape = Shape::Capsule;
  bool flange_end = false;  ///< ignores the gripped or held object
  bool base_mount = false;  ///< ignores the table
};

/// The arm as pieces between points of the chain: [0] the base frame origin, [2i - 1] the corner
/// of DH row i (between its a and d pieces), [2i] frame i's origin, [13] the TCP.
class ArmCollisionModel {
 public:
  static constexpr int kPoints = 2 * kDof + 2;
  using Points = std::array<Vector3, kPoints>;

  explicit ArmCollisionModel(const RobotModel& robot);

  /// 3 % of the sum of |a| + |d| over the DH rows (as the studio draws links), m.
  static double defaultLinkRadius(const RobotModel& robot);
  /// Link k's radius: the robot file's link_radius, or the default.
  double linkRadius(int link) const { return link_radius_[static_cast<size_t>(link)]; }
  const std::vector<ArmPiece>& pieces() const { return pieces_; }
  /// "link 3 (j3)", "link 0 (base)".
  std::string linkLabel(int link) const;

  /// The chain's points at a configuration.
  void points(const LinkFrames& frames, Points& out) const;

 private:
  std::vector<ArmPiece> pieces_;
  std::array<double, kDof + 1> link_radius_{};
  std::array<std::string, kDof + 1> link_names_;
  std::array<double, kDof> d_{};
  bool modified_ = true;
  bool general_ = false;  ///< a general chain: points from the joint origins
};

struct ArmCheckOptions {
  double table_tolerance = 1e-6;    ///< m: deeper into the table is a hit
  double object_tolerance = 0.001;  ///< m: deeper into an object, an obstacle or the arm is a hit
};

/// What the flange end leaves out and how far distances are measured, for one check.
struct ArmQuery {
  int held = -1;  ///< the held object: the flange end ignores it, it is checked as a part
  /// The object the tool is lined up on (coming down to grip it, or leaving it): likewise.
  int gripped = -1;
  /// Pairs farther than this are not measured (the result's clearance then stays above it).
  double distance_cutoff = std::numeric_limits<double>::infinity();
  /// The same for the arm against itself; infinite: distance_cutoff. The planner measures its
  /// own links only as far as the motion to the next sample needs, the router's clearance twice
  /// as far as its cutoff (it halves them: CollisionChecker::checkClearance).
  double self_distance_cutoff = std::numeric_limits<double>::infinity();
  /// 0 open .. 1 closed: where the tool's fingers are (ToolShape::open_offset).
  double gripper_closed = 1;
  /// The held object's grasp frame in the world for this check; null: its pose as set by
  /// setObjectPose (the simulator moves it every step).
  const Pose* X_WG_held = nullptr;
  /// Also the arm against itself (pairs of links that are not adjacent, selfPairChecked).
  bool self = true;
  /// Stop at the first hit: the answer is only whether something touches (the hits then hold
  /// one, and no distance is kept; with distances_as_bounds its depth may be less than the
  /// exact one).
  bool first_hit = false;
  /// Only the least distances and the hits count (a margin, a yes/no answer): a pair that
  /// cannot be the least (its bound lies beyond the cutoff or the least so far) is bounded, not
  /// measured, and with first_hit a bound that decides contact serves (collision/convex_pair.hpp,
  /// Answer). The least distances and the hits come out the same. Off: every pair within the
  /// cutoff is measured exactly (reports).
  bool distances_as_bounds = false;
  /// With distances_as_bounds, for a margin alone (a line check): a pair in contact or nearly
  /// may be given a lower bound on its signed distance even where it is the least (a distance
  /// no larger, a depth no smaller than the exact ones), where that bound decides that it is
  /// not deeper than its tolerance. The hits are exact; the least distances may be less.
  bool margin_only = false;
  /// With distances_as_bounds (not margin_only): a pair known to touch deeper than its
  /// tolerance may be given a lower bound on its depth (the capsule inside a cylinder, a core
  /// inside one), where FCL's EPA would measure it. Which pairs are hits comes out the same;
  /// their depths may be less. For a router's clearance, of which only the sign counts there.
  /// The pairs are then taken nearest first: the hits may come in another order, and an exact
  /// tie of least distances may name another pair.
  bool hit_depths_as_bounds = false;
  /// With hit_depths_as_bounds, for a clearance of which only the sign counts in contact: a
  /// cylinder against a box that may touch and is neither proven apart nor known to be deeper
  /// than its tolerance is answered as touching (convex::Answer::Sign), where FCL's GJK and EPA
  /// would measure it. A hit may then come out as touching (distance 0): the least distance is 0
  /// either way. The router's clearance (CollisionChecker::checkClearance).
  bool contact_sign_only = false;
  /// When set, filled with the lever arms at this configuration, m/rad: per joint, the largest
  /// distance from that joint's axis of a point of the parts it moves (links beyond it, the
  /// tool's solids, the held object; each part by its bounding capsule or sphere), so turning
  /// joint i alone by dq moves no such point farther than lever_i |dq| while no other joint
  /// moves. A prismatic joint's entry is 1 (its parts move as far as it does). For the router's
  /// continuous checks (planning/configuration_validity.hpp), whose global bound
  /// (displacementBound) takes the chain at full stretch.
  JointVector* lever_arms = nullptr;
};

/// The arm side of a pair: a link's pieces, one of the tool's solids, the held object.
struct ArmPart {
  enum class Kind : std::uint8_t { Link, Tool, Held };
  Kind kind = Kind::Link;
  int index = 0;  ///< the link (0..6), the tool shape, the object held
  friend bool operator==(const ArmPart&, const ArmPart&) = default;
};

/// What it meets: the table, a resting object, a fixed obstacle, or one of the arm's own links.
struct CellBody {
  enum class Kind : std::uint8_t { Table, Object, Obstacle, Link };
  Kind kind = Kind::Table;
  int index = -1;  ///< the object, obstacle or link; -1 for the table
  friend bool operator==(const CellBody&, const CellBody&) = default;
};

/// One part in contact with a body deeper than the tolerance.
struct ArmHit {
  int link = 0;     ///< the part's link (the tool's solids and the held object: 6)
  int object = -1;  ///< the object hit, -1 when the body is not an object
  /// m: the least translation that separates them (FCL's signed distance, GJK + EPA; for the
  /// table the half-space's contact depth; for a mesh FCL's contact depth)
  double penetration = 0;
  ArmPart part;
  CellBody body;
};

struct ArmCheckResult {
  std::vector<ArmHit> hits;  ///< at most one per part and body, deepest piece
  /// The smallest distance of a checked part-body pair against the cell (table, objects,
  /// obstacles), m (0 in contact), and that pair; infinity when every pair lay beyond the cutoff.
  /// The closest approach as reports say it: the held object counts against the obstacles only
  /// (it rests on the table or an object when it is gripped and let go).
  double clearance = std::numeric_limits<double>::infinity();
  int clearance_link = -1;
  int clearance_object = -2;  ///< -1 table, -2 none or not an object
  ArmPart clearance_part;
  CellBody clearance_body{CellBody::Kind::Table, -2};  ///< index -2: none
  /// The same for the arm against itself (both sides move).
  double self_clearance = std::numeric_limits<double>::infinity();
  ArmPart self_part;
  CellBody self_body{CellBody::Kind::Link, -2};
  /// The signed clearance of every measured pair against the cell, the held object's included,
  /// m: the least distance when nothing touches, minus the deepest penetration when something
  /// does (within tolerance or not). The margin a motion has (motionMargin).
  double signed_clearance = std::numeric_limits<double>::infinity();
  /// The same for the arm against itself.
  double self_signed_clearance = std::numeric_limits<double>::infinity();
  /// m: the least over the checked pairs against the cell of (signed distance + the pair's
  /// tolerance): how far a point may move before a pair touches deeper than its tolerance (a
  /// table pair and an obstacle pair have different ones).
  double contact_margin = std::numeric_limits<double>::infinity();
};

/// The model plus the cell (table top, objects, obstacles) and the tool's solids, FCL shapes
/// built once.
class ArmCollisionChecker {
 public:
  /// `objects` as in the task file: the grasp frame is the centre of the top face, z into the
  /// box. The poses are the initial ones; setObjectPose moves them.
  ArmCollisionChecker(const RobotModel& robot, std::optional<double> table_z,
                      const std::vector<ObjectSpec>& objects, ArmCheckOptions options = {});
  /// The whole cell and the tool's solids on the flange.
  ArmCollisionChecker(const RobotModel& robot, const Cell& cell, const ToolGeometry& tool,
                      ArmCheckOptions options = {});
  ~ArmCollisionChecker();
  ArmCollisionChecker(ArmCollisionChecker&&) noexcept;
  ArmCollisionChecker& operator=(ArmCollisionChecker&&) noexcept;

  const ArmCollisionModel& model() const;
  const ArmCheckOptions& options() const;
  void setObjectPose(int object, const Pose& X_WG);

  /// The arm at `frames` (computeLinkFrames) against the table, every object and obstacle, and
  /// itself.
  void check(const LinkFrames& frames, const ArmQuery& query, ArmCheckResult& out) const;
  ArmCheckResult check(const LinkFrames& frames, const ArmQuery& query = {}) const;

  /// Whether the pair of links (0..6) is checked against each other: not adjacent, not touching
  /// through a link without length between them, not in the robot file's collision.ignore.
  bool selfPairChecked(int link_a, int link_b) const;

  /// Labels for messages: "link 3 (j3)", "tool 'finger_left'", "the held object 'cube'";
  /// "the table", "object 'cube'", "obstacle 'post'", "link 1 (j1)".
  std::string partLabel(const ArmPart& part) const;
  std::string bodyLabel(const CellBody& body) const;
  /// The name alone: "post", "cube", "table", "link 1 (j1)" (the JSON's "obstacle").
  std::string bodyName(const CellBody& body) const;

  /// An upper bound on how far any point of the arm, the tool's solids or a held object
  /// reaching `held_reach` from the TCP moves between q0 and q1 along the straight joint line:
  /// sum over joints of |q1_i - q0_i| times the farthest such point can lie from joint i's
  /// axis (the chain's lengths beyond it plus the radii), m.
  double displacementBound(const JointVector& q0, const JointVector& q1,
                           double held_reach = 0) const;
  /// The farthest point of the object from the TCP when it is held at X_TO, m.
  double heldReach(int object, const Pose& X_TO) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pickplace
