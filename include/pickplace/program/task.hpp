#pragma once
// The pick-and-place task, as read from a task file (docs/task-file.md): the robot with its tool,
// the home pose, the objects, the table, named poses and work-object frames, and either a list
// of pick-and-place tasks or an explicit program of moves. Everything is in SI (m, rad, s) and
// every reference (object, named pose, frame) has been resolved and checked by the reader.
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pickplace/collision/cell.hpp"
#include "pickplace/core/types.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/kinematics/ik.hpp"
#include "pickplace/motion/profiles.hpp"
#include "pickplace/program/io_settings.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace {

/// Joint-space (PTP) moves: the minimum time under the joint limits scaled by `speed`.
struct JointMotion {
  ProfileType profile = ProfileType::Lspb;
  /// Fraction (0, 1] of the joint limits, a speed override: velocities times s, accelerations
  /// times s^2 (motion/joint_move.hpp).
  double speed = 0.5;
  /// lspb only: the blend time as a fraction (0, 0.5] of each move (the report's 0.2), the
  /// shortest such move within the limits; nullopt: the minimum-time trapezoid.
  std::optional<double> blend;
};

/// Straight-line (LIN) moves of the TCP.
struct LinearMotion {
  ProfileType profile = ProfileType::Lspb;  ///< lspb or scurve
  double speed = 0.1;                       ///< TCP speed [m/s]
  double acceleration = 1.0;                ///< TCP acceleration [m/s^2]
  double rotation_speed = 1.5;              ///< TCP rotation speed [rad/s]
};

struct GripperTiming {
  double close = 0.5;  ///< s
  double open = 0.5;   ///< s
};

struct MotionSettings {
  JointMotion joint;
  LinearMotion linear;
  GripperTiming gripper;
  double dt = 0.001;  ///< sample time of the plan and the simulation [s]
};

/// Tolerances of the checks in planning and simulation.
struct CheckSettings {
  double attach_distance = 0.002;       ///< TCP to grasp frame when the gripper closes [m]
  double attach_angle = 5 * kDegToRad;  ///< between tool z and grasp z [rad]
  double support_distance = 0.001;      ///< a released object's bottom to its support [m]
  double table_clearance = 1e-6;        ///< how far below the table top counts as below [m]
};

/// Routing of joint moves around what they would hit (docs/routing.md).
struct PlanningSettings {
  bool avoid_collisions = true;  ///< a colliding PTP is replaced by a collision-free path
  double clearance = 0;          ///< m the routed path keeps from everything
  std::uint32_t seed = 1;        ///< the same seed, the same path
  double time_limit = 1;         ///< s the search may take per move
};

/// A named pose or a move target: joints, or a TCP pose in the world (with an optional IK
/// branch for joint moves to it).
struct Target {
  enum class Kind : std::uint8_t { Joints, Cartesian };
  Kind kind = Kind::Joints;
  JointVector q = JointVector::Zero();  ///< Joints
  Pose X_WT = Pose::Identity();         ///< Cartesian: the TCP in the world
  std::optional<Branch> branch;         ///< Cartesian: the IK branch a joint move goes to
  std::string description;              ///< for messages: "named pose 'ready'"

  static Target joints(const JointVector& q, std::string description);
  static Target pose(const Pose& X_WT, std::string description);
};

/// One pick-and-place task: the report's cycle for one object.
struct PickPlaceTask {
  std::string name;    ///< "pick cube" unless given
  std::string object;  ///< the object picked
  /// Where the grasp frame goes. When `on` names an object, the place pose is on top of that
  /// object where it is when this task runs, and X_WG_place is its pose relative to that
  /// object's grasp frame instead (identity moved up by this object's height by default).
  Pose X_WG_place = Pose::Identity();
  std::string on;
  double approach_pick = 0.05;   ///< m back along the tool z axis above the pick
  double approach_place = 0.05;  ///< m above the place
  std::vector<Target> via;       ///< joint moves passed between the pick and the place
  JointMotion joint;             ///< motion of this task (the file's, with the task's overrides)
  LinearMotion linear;
  int line = 0;  ///< 1-based line in the task file, 0 when unknown
};

/// The moves the tasks expand into, also written directly in the explicit program form.
enum class StageKind : std::uint8_t { Ptp, Lin, Grip, Release, Wait };
/// "ptp" | "lin" | "grip" | "release" | "wait".
std::string_view stageKindName(StageKind kind);

struct Step {
  StageKind kind = StageKind::Wait;
  std::string name;     ///< stage name: "approach cube", "movel 'above_bin'", ...
  Target target;        ///< ptp, lin
  std::string object;   ///< grip, release: the object meant (empty: whatever is there / held)
  double duration = 0;  ///< grip, release, wait [s]
  JointMotion joint;
  LinearMotion linear;
  int task = -1;          ///< 0-based task index, -1 outside tasks
  int program_step = -1;  ///< 0-based index into the explicit program, -1 outside it
  std::string context;    ///< the owner for messages: "task 1 (pick cube)" or "step 3 (movel)"
};

struct TaskFile {
  std::string source;                      ///< file name or "<default>"
  std::string robot_name;                  ///< as written: built-in name or a file
  RobotModel robot;                        ///< with the task's tool
  JointVector home = JointVector::Zero();  ///< the cycle starts and ends here
  std::vector<ObjectSpec> objects;         ///< in file order, patterns expanded
  std::optional<double> table_z;           ///< table top [m]; nullopt: no table
  std::map<std::string, Pose> frames;      ///< work-object frames, resolved to the world
  std::map<std::string, Target> poses;     ///< named poses, resolved
  MotionSettings motion;                   ///< the file's defaults
  CheckSettings checks;
  PlanningSettings planning;
  std::vector<PickPlaceTask> tasks;  ///< the task form (pallets expanded)
  std::vector<Step> program;         ///< the explicit program form
  bool explicit_program = false;     ///< program (true) or tasks (false)
  IoSettings io;                     ///< the controller's outputs for exported programs
  std::vector<Obstacle> obstacles;   ///< fixed things that are never picked, in file order
  ToolGeometry tool_geometry;        ///< the tool's solids on the flange; empty: none

  const ObjectSpec* findObject(std::string_view name) const;
};

/// The cell as the collision checks see it: the table, the objects where they rest at the
/// start, the obstacles.
Cell cellOf(const TaskFile& task);

}  // namespace pickplace
