#pragma once
// Plans and runs as JSON (for the CLI's --json and the studio's /api/plan, /api/simulate) and a
// plan's samples as CSV. SI units: s, rad, m. Poses as 4x4 matrices {"matrix": [[...]x4]}.
#include <nlohmann/json.hpp>
#include <string>

#include "pickplace/core/error.hpp"
#include "pickplace/program/planner.hpp"
#include "pickplace/sim/simulator.hpp"

namespace pickplace {

/// {"matrix": 4x4 rows, "position": [x, y, z]} [m].
nlohmann::json poseToJson(const Pose& X);

/// The plan report: {"cycle_time_s", "stages": [{"name", "kind", "start_s", "end_s",
/// "duration_s", "task", "context", "object"}], "gripper_events", "peak_speed_fraction" [6],
/// "peak_acceleration_fraction" [6], "min_manipulability", "objects", "table_z", ...}; with
/// samples also {"samples": {"t", "q", "qd", "qdd", "tcp", "gripper", "stage"}}.
nlohmann::json planToJson(const Plan& plan, bool with_samples = false);

/// The run: {"ok", "objects": [{"name", "size", "initial_pose", "final_pose", "resting_on"}],
/// "events": [{"t", "event", "object", "message", "stage"}], "violations", "warnings"}; with
/// samples also {"samples": {"t", "q", "tcp", "gripper", "held"}}.
nlohmann::json runToJson(const Run& run, bool with_samples = false);

/// CSV of the plan: t,q1..q6,qd1..qd6,qdd1..qdd6,tcp_x,tcp_y,tcp_z,gripper (SI; gripper 0 open
/// .. 1 closed).
Result<std::string> planToCsv(const Plan& plan);

}  // namespace pickplace
