#pragma once
// Program -> Plan: the tasks expand into the report's cycle (PTP above the pick, LIN down, grip,
// LIN up, PTP above the place, LIN down, release, LIN up; home at the start and the end), the
// moves are planned with the motion library into one timed joint trajectory, and the result is
// checked before it is returned: every pose reachable, joint limits (position, velocity,
// acceleration), one IK branch along every line, the TCP and the held object (as the gripper
// timeline has it) never below the table top. The first failure names the task, the stage and
// the reason:
//   "task 1 (pick cube), above pick: the point above the pick is out of reach by 312.0 mm".
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "pickplace/core/error.hpp"
#include "pickplace/motion/trajectory.hpp"
#include "pickplace/program/gripper_timeline.hpp"
#include "pickplace/program/plan_samples.hpp"
#include "pickplace/program/task.hpp"

namespace pickplace {

/// Where a move rounds its end point instead of stopping there (zone > 0): the time the next
/// stage starts before this one ends, the two moves running at once (motion/blend.hpp).
struct StageBlend {
  double start_s = 0;  ///< the next stage's start
  double end_s = 0;    ///< this stage's end
  double reach_m = 0;  ///< the farthest the blended TCP path comes from the point [m]
};

/// A stretch of a move over which one limit binds (program/stage_limits.hpp): the limit within
/// 0.5 % of its value at every sample of [from_s, to_s].
struct StageLimitSpan {
  /// "j2 velocity", "j3 acceleration", "j1 jerk" (the move's own limits: a PTP's at its
  /// speed fraction), "TCP speed" (a line's programmed speed).
  std::string limit;
  double from_s = 0, to_s = 0;  ///< s, plan time
};

/// One stage of the plan: one move, gripper action or wait. Stages follow each other in time,
/// except that a stage blended into the next overlaps it by its blend.
struct Stage {
  std::string name;  ///< "above pick", "approach pick", "grip", ..., "home"
  StageKind kind = StageKind::Wait;
  double start_s = 0;
  double end_s = 0;
  int task = -1;        ///< 0-based task index, -1 outside tasks (the return home, programs)
  std::string context;  ///< "task 1 (pick cube)", "step 3 (movel)", "return home"
  std::string object;   ///< grip/release: the object (planned), may be empty
  int first_sample = 0, last_sample = 0;  ///< sample indices (Plan::sample_times), inclusive
  /// ptp, lin: the zone radius of the end point [m] as planned: 0 at a fine point (the
  /// default, and always before a grip, release or wait and at the last move).
  double zone_m = 0;
  std::optional<StageBlend> blend;  ///< set when the zone rounds the point
  /// A joint move routed around what its straight move would hit (docs/routing.md): the names
  /// of those obstacles ("table", an object's); empty when the move is the plain PTP.
  std::vector<std::string> routed_around{};
  int routed_waypoints = 0;  ///< inner waypoints of the routed path
  /// ptp, lin: which limit binds where, in time order (empty where none does).
  std::vector<StageLimitSpan> limited_by{};
  double duration() const { return end_s - start_s; }
};

/// A part of the arm (a link, a tool solid, the held object) in contact with something deeper
/// than the tolerance, once per stage, part and body: its deepest point.
struct PlanCollision {
  int stage = 0;         ///< index into Plan::stages
  std::string part;      ///< "link 3 (j3)", "tool 'finger_left'", "the held object 'cube'"
  std::string obstacle;  ///< the body's name: "post", "cube", "table", "link 1 (j1)"
  std::string body;      ///< the same as a sentence says it: "obstacle 'post'", "the table"
  double t_s = 0;        ///< s, where it is deepest
  double first_t_s = 0;  ///< s, the first contact found
  double depth_m = 0;    ///< m, the penetration
  double last_t_s = 0;   ///< s, the last contact found (the studio draws the part red till then)
};

/// The closest approach of the arm (links, tool) to the cell and of the held object to the
/// obstacles over the plan (ArmCheckResult::clearance; the arm against itself is checked for
/// contact only).
struct PlanClearance {
  /// m; 0 in contact; infinity when nothing lay within reach of the check.
  double distance_m = std::numeric_limits<double>::infinity();
  std::string part;      ///< "link 5 (j5)"
  std::string obstacle;  ///< "table", "post", "cube", "link 1 (j1)"
  double t_s = 0;
  int stage = 0;
};

/// Peaks over the whole plan and the place they occur.
struct PlanReport {
  double cycle_time_s = 0;
  std::array<double, kDof> peak_speed_fraction{};         ///< max |qd_i| / max_velocity_i
  std::array<double, kDof> peak_acceleration_fraction{};  ///< max |qdd_i| / max_acceleration_i
  double min_manipulability = 0;                          ///< lowest along the path [m^3]
  double min_manipulability_t = 0;                        ///< s
  int min_manipulability_stage = 0;
  double min_table_clearance = 0;         ///< lowest TCP or held-object point above the table [m]
  double tcp_path_length = 0;             ///< m
  int ik_solves = 0;                      ///< IK solutions computed by the line planner
  std::vector<std::string> warnings;      ///< e.g. a line slowed down near a singularity
  std::vector<PlanCollision> collisions;  ///< empty for a plan that is returned
  PlanClearance clearance;                ///< with PlanOptions::check_collisions
};

/// A line's IK knots lie at least this far apart in its nominal time [s] (its own dt where that
/// is coarser), and are refined where the TCP between them would leave the line by more than
/// 1e-7 m or its orientation by 1e-6 rad (motion/cartesian_move.hpp): the plan's sample time
/// does not set them, so a plan holds a few knots per line, not one per sample.
inline constexpr double kLineIkPeriod = 0.005;

/// The one range of a plan's sample time (motion.dt, plan --dt, the studio) [s].
inline constexpr double kMinSampleTime = 1e-4;
inline constexpr double kMaxSampleTime = 0.1;
/// At most this many samples per plan (2.7 h of cycle at 1 ms): a longer cycle or a finer dt is
/// refused with a limit error before any sample is made. The plan holds their times as runs, not
/// the samples, but every check evaluates each one (about 1 us a sample).
inline constexpr double kMaxPlanSamples = 1e7;

struct Plan;

struct PlanOptions {
  /// Sample time of the plan, in [kMinSampleTime, kMaxSampleTime]; 0 = the file's motion.dt.
  double dt = 0;
  /// Check the arm, the tool and the held object against the cell and itself at every sample
  /// and between samples (docs/collision.md); a contact fails the plan (ErrorKind::Collision).
  bool check_collisions = true;
  /// The reference for tests: the collision pass checks every sample, instead of only those
  /// the margin of an earlier check does not cover. The hits and the closest approach are the
  /// same either way.
  bool collision_check_every_sample = false;
  /// When set, receives every collision found, also when the plan fails with one.
  std::vector<PlanCollision>* collisions_out = nullptr;
  /// When set and the plan fails on a collision alone (every other check passed), receives the
  /// plan as checked: its report's collisions and a clearance of 0 at the first contact. A
  /// viewer plays the collision back without planning again (the studio).
  std::optional<Plan>* colliding_plan_out = nullptr;
};

struct Plan {
  TaskFile task;              ///< the program it came from (robot, objects, table, settings)
  std::vector<Step> steps{};  ///< the expanded program, one per stage
  Trajectory trajectory{};
  double dt = 0.001;
  /// The samples' times: on the dt grid from 0, plus every stage boundary (each boundary one
  /// sample), with each one's segment and stage. The samples themselves are evaluated on
  /// demand (PlanSamples, program/plan_samples.hpp): a plan holds its segments, not its samples.
  SampleTimes sample_times{};
  std::vector<Stage> stages{};
  std::vector<GripperEvent> events{};  ///< the grip and release stages, in time order
  /// What each event does (one action per event): what is attached, held and released, when
  /// and where. The planner's checks, the simulator and the plan JSON read it.
  GripperTimeline gripper_timeline{};
  PlanReport report{};
};

/// The tasks (or the explicit program) as the list of moves they stand for.
Result<std::vector<Step>> expandProgram(const TaskFile& task);

/// Expands, plans and checks. The error names the task, the stage and the reason.
Result<Plan> planProgram(const TaskFile& task, const PlanOptions& options = {});

}  // namespace pickplace
