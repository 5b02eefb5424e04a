#pragma once
// Plans and runs as JSON (for the CLI's --json and the studio's /api/plan, /api/simulate) and a
// plan's samples as CSV. SI units: s, rad, m. Poses as 4x4 matrices {"matrix": [[...]x4]}.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pickplace/core/error.hpp"
#include "pickplace/program/planner.hpp"
#include "pickplace/sim/simulator.hpp"

namespace pickplace {

/// {"matrix": 4x4 rows, "position": [x, y, z]} [m].
nlohmann::json poseToJson(const Pose& X);

/// Plan::gripper_timeline, one entry per gripper event in time order (docs/planning.md):
/// {"kind": "close"|"open", "start_s", "end_s", "stage", "object" (the one meant, or null),
/// "outcome" (gripOutcomeName), "attached" / "released" (the object this event attaches /
/// lets go, or null), "concerns" (the object the outcome is about: also the one still held,
/// the named one out of tolerance, the nearest one out of reach; or null), "distance_m" and
/// "angle_rad" (TCP to that object's grasp frame at end_s, or null), "reason" (why nothing is
/// attached / held, or null), "pose" (attached: where the object was; released: where it ends;
/// else null), "held" (the object held once the event is done, or null), "grasp" (its grasp
/// frame in the tool frame X_TO, or null), "tcp" (the TCP at end_s), "closed_start",
/// "closed_end" (0 open .. 1 closed, linear in between)}. Poses as poseToJson.
nlohmann::json gripperTimelineJson(const Plan& plan);

/// The collisions of a plan (PlanCollision): [{"stage", "part", "obstacle", "t_s" (deepest),
/// "first_t_s", "last_t_s" (the first and last contact found), "depth_m"}]. In the plan report, and
/// in the failure JSON of a plan that collides (docs/planning.md).
nlohmann::json collisionsJson(const std::vector<PlanCollision>& collisions);

/// How much of an obstacle's shape the JSON carries: the report names a mesh and counts its
/// triangles; a viewer (the studio's scene) gets X_WO as a 4x4 "matrix" and the mesh itself.
enum class ObstacleGeometry : std::uint8_t { Summary, ForDrawing };

/// A fixed obstacle: {"name", "shape" ("box", "cylinder", "sphere", "mesh"), "pose" (poseToJson
/// of X_WO), "color" (or null), "size" (box), "radius" (cylinder, sphere), "height" (cylinder),
/// "mesh" (the name written), "triangles" (mesh: their count, or ForDrawing [[i, j, k]] with
/// "vertices" [[x, y, z]] in X_WO); ForDrawing adds "matrix" (X_WO, rows)}, lengths in m.
nlohmann::json obstacleJson(const Obstacle& obstacle,
                            ObstacleGeometry geometry = ObstacleGeometry::Summary);
nlohmann::json obstaclesJson(const std::vector<Obstacle>& obstacles,
                             ObstacleGeometry geometry = ObstacleGeometry::Summary);

/// The plan report: {"cycle_time_s", "stages": [{"name", "kind", "start_s", "end_s",
/// "duration_s", "task", "context", "object"}], "gripper_events", "gripper_timeline"
/// (gripperTimelineJson), "peak_speed_fraction" [6], "peak_acceleration_fraction" [6],
/// "min_manipulability", "objects", "table_z", "obstacles" (obstaclesJson), "collisions"
/// (collisionsJson: empty for a plan), "clearance_m" (the closest approach of the arm and the
/// tool to the cell, of the held object to the obstacles; null when nothing was within reach) and
/// "clearance_at" {"part", "obstacle", "t_s", "stage"} (or null), ...}; with samples also
/// {"samples": {"t", "q", "qd", "qdd", "tcp", "gripper", "stage"}}.
nlohmann::json planToJson(const Plan& plan, bool with_samples = false);

/// How planToJsonText writes a plan.
struct PlanJsonOptions {
  bool with_samples = true;
  /// Keep about this many samples: every k-th (k = ceil(count / max_samples)) plus the first
  /// and last sample of every stage, so stage boundaries and gripper events stay exact. 0 = all.
  std::size_t max_samples = 0;
  /// Every sample value rounded to this many decimal places of its SI unit (6: 1e-6 s, rad,
  /// rad/s, rad/s^2, m, gripper fraction); -1 = full precision (the shortest text that reads
  /// back as the same double, as planToJson and the CSV write it).
  int sample_decimals = -1;
};

/// The indices of the samples PlanJsonOptions::max_samples keeps, ascending (every index when
/// max_samples is 0 or not below the sample count).
std::vector<std::size_t> thinnedSampleIndices(const Plan& plan, std::size_t max_samples);

/// planToJson(plan, with_samples) as JSON text, the samples written straight into the text (no
/// JSON tree: a plan has ~10^4 samples of 24 numbers). With max_samples the stages'
/// first_sample/last_sample index the kept samples, "sample_count" is the kept count and
/// "samples_total", "sample_stride" say how they were thinned; "sample_decimals" is the
/// precision (null: full). `extra`'s members (an object) are added at the top level.
std::string planToJsonText(const Plan& plan, const PlanJsonOptions& options = {},
                           const nlohmann::json& extra = nlohmann::json::object());

/// The samples object {"t", "q", "qd", "qdd", "tcp", "gripper", "stage"} of planToJsonText
/// for the rows given (gripper and stage one value per row), at `decimals` (-1: full precision).
std::string sampleColumnsJsonText(const std::vector<TrajectorySample>& rows,
                                  const std::vector<double>& gripper, const std::vector<int>& stage,
                                  int decimals);

/// The run: {"ok", "objects": [{"name", "size", "initial_pose", "final_pose", "resting_on"}],
/// "events": [{"t", "event", "object", "message", "stage"}], "violations", "warnings"}; with
/// samples also {"samples": {"t", "q", "tcp", "gripper", "held"}}.
nlohmann::json runToJson(const Run& run, bool with_samples = false);

/// The one CSV layout of `plan --csv`, `traj --csv` and /api/plan/csv (docs/planning.md):
/// t [s], q1..q6 [rad], qd1..qd6 [rad/s], qdd1..qdd6 [rad/s^2], tcp_x,tcp_y,tcp_z [m],
/// tcp_qw,tcp_qx,tcp_qy,tcp_qz (the TCP's unit quaternion, its sign kept continuous from sample
/// to sample, the first with qw >= 0), gripper (0 open .. 1 closed), stage (0-based index of
/// the stage the sample belongs to). `gripper` and `stage` hold one value per sample.
Result<std::string> trajectoryCsv(const std::vector<TrajectorySample>& samples,
                                  const std::vector<double>& gripper,
                                  const std::vector<int>& stage);

/// The plan in that layout.
Result<std::string> planToCsv(const Plan& plan);

}  // namespace pickplace
