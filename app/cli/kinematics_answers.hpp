#pragma once
// The answers of fk and ik as JSON and text, shared by the single-pose commands, their --batch
// lines (batch_lines.hpp) and the fuzz target of those lines.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pickplace/core/error.hpp"
#include "pickplace/core/types.hpp"
#include "pickplace/kinematics/ik.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace::cli {

/// "joint 2 (shoulder) at 200.000 deg is outside its limits [-135.000, 135.000] deg", one per
/// joint outside its limits.
std::vector<std::string> jointLimitWarnings(const RobotModel& model, const JointVector& q);

/// fk's JSON: matrix, position (m, or mm with length_scale 1e3: "length_unit" says which), rpy
/// [rad], quaternion (w, x, y, z), manipulability [m^3], within_limits, warnings, [frames].
nlohmann::json fkJson(const RobotModel& model, const JointVector& q, bool with_frames,
                      double length_scale);

/// 16 numbers, row-major, translation in m times length_scale (kMmToM for mm); the last row
/// must be 0 0 0 1 and the rotation orthonormal.
Result<Pose> parseMatrix(const std::string& text, double length_scale, const std::string& what);

/// A solve and the choice among its solutions (the nearest within the limits to the reference,
/// or the nearest of one branch). Every solution is checked by forward kinematics against the
/// pose asked for: one that does not reproduce it is dropped (IkSolver::verify).
struct Solved {
  IkResult result;
  const IkSolution* chosen = nullptr;
  std::string choice_error;  ///< why none was chosen
};
Solved solve(const IkSolver& solver, const Pose& X, const JointVector& reference,
             const std::optional<Branch>& branch);

/// ik's JSON: robot, solver, solutions [{q [rad], branch, within_limits, singularity}], chosen,
/// count, and the error when none was chosen.
nlohmann::json solvedJson(const IkSolver& solver, const Solved& s, bool all);

}  // namespace pickplace::cli
