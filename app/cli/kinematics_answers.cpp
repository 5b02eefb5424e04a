#include "cli/kinematics_answers.hpp"

#include <fmt/format.h>

#include <cmath>

#include "cli/cli_util.hpp"
#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/formats/json.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"

namespace pickplace::cli {

std::vector<std::string> jointLimitWarnings(const RobotModel& model, const JointVector& q) {
  std::vector<std::string> warnings;
  for (int i = 0; i < kDof; ++i) {
    const JointLimits& l = model.limits(i);
    if (q[i] >= l.min && q[i] <= l.max) continue;
    warnings.push_back(fmt::format(
        "joint {} ({}) at {:.3f} deg is outside its limits [{:.3f}, {:.3f}] deg", i + 1,
        quoteInput(model.joint(i).name), q[i] * kRadToDeg, l.min * kRadToDeg, l.max * kRadToDeg));
  }
  return warnings;
}

nlohmann::json fkJson(const RobotModel& model, const JointVector& q, bool with_frames,
                      double length_scale) {
  const LinkFrames frames = linkFrames(model, q);
  const auto scaled = [&](const Pose& X) {
    Pose S = X;
    S.translation() *= length_scale;
    return matrixJson(S);
  };
  const Pose& X = frames.tcp();
  const Rpy rpy = rpyFromRotation(X.linear());
  const Quaternion quat = quaternionFromRotation(X.linear());
  nlohmann::json j;
  j["matrix"] = scaled(X);
  j["position"] = vectorJson(Vector3(X.translation() * length_scale));
  j["length_unit"] = length_scale == 1.0 ? "m" : "mm";
  j["rpy"] = {rpy.roll, rpy.pitch, rpy.yaw};
  j["quaternion"] = {quat.w(), quat.x(), quat.y(), quat.z()};
  j["manipulability"] = manipulability(jacobian(frames));
  const std::vector<std::string> warnings = jointLimitWarnings(model, q);
  j["within_limits"] = warnings.empty();
  j["warnings"] = warnings;
  if (with_frames) {
    j["frames"] = nlohmann::json::array();
    for (const Pose& F : frames.X_W) j["frames"].push_back(scaled(F));
  }
  return j;
}

Result<Pose> parseMatrix(const std::string& text, double length_scale, const std::string& what) {
  auto values = parseNumberList(text, 16, what);
  if (!values) return tl::unexpected(values.error());
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) M(r, c) = (*values)[static_cast<size_t>(4 * r + c)];
  }
  if (M(3, 0) != 0 || M(3, 1) != 0 || M(3, 2) != 0 || M(3, 3) != 1) {
    return fail(fmt::format("{}: the last row must be 0 0 0 1, got {} {} {} {}", what, M(3, 0),
                            M(3, 1), M(3, 2), M(3, 3)));
  }
  Pose X = Pose::Identity();
  X.linear() = M.topLeftCorner<3, 3>();
  X.translation() = M.topRightCorner<3, 1>() * length_scale;
  if (!isRotation(X.linear(), 1e-6)) {
    const Rotation& R = X.linear();
    return fail(fmt::format(
        "{}: the rotation part is not orthonormal (max |R^T R - I| = {:.3g}, det R = {:.6g}; "
        "tolerance 1e-6)",
        what, (R.transpose() * R - Rotation::Identity()).cwiseAbs().maxCoeff(), R.determinant()));
  }
  return X;
}

Solved solve(const IkSolver& solver, const Pose& X, const JointVector& reference,
             const std::optional<Branch>& branch) {
  Solved s;
  s.result = solver.solveAll(X, reference);
  if (branch) {
    double best = INFINITY;
    bool exists = false;
    for (const IkSolution& sol : s.result) {
      if (!(sol.branch == *branch) || !sol.has_branch) continue;
      exists = true;
      if (!sol.within_limits) continue;
      const double d = jointDistance(sol.q, reference);
      if (d < best) {
        best = d;
        s.chosen = &sol;
      }
    }
    if (!s.chosen) {
      s.choice_error =
          s.result.empty() ? s.result.describe()
          : exists
              ? fmt::format("the {} solution is outside the joint limits", branchLabel(*branch))
              : fmt::format("branch {} has no solution for this pose", branchLabel(*branch));
    }
  } else {
    s.chosen = nearestSolution(s.result, reference);
    if (!s.chosen) s.choice_error = s.result.describe();
  }
  return s;
}

namespace {
std::string label(const IkSolution& s) {
  return s.has_branch ? branchLabel(s.branch) : "numeric";
}
}  // namespace

nlohmann::json solvedJson(const IkSolver& solver, const Solved& s, bool all) {
  nlohmann::json j;
  j["robot"] = solver.model().name();
  j["solver"] = s.result.diagnostics.analytic ? "analytic" : "numeric";
  j["ik_class"] = solver.solverClass();  // "opw", "ur" or "numeric"
  j["solutions"] = nlohmann::json::array();
  j["chosen"] = nullptr;
  int index = 0;
  for (const IkSolution& sol : s.result) {
    if (!all && !sol.within_limits) continue;
    nlohmann::json js;
    js["q"] = vectorJson(sol.q);
    js["branch"] = label(sol);
    js["within_limits"] = sol.within_limits;
    if (sol.has_branch) {
      js["singularity"] = {{"wrist", sol.singularity.wrist},
                           {"shoulder_m", sol.singularity.shoulder},
                           {"elbow", sol.singularity.elbow}};
    }
    if (&sol == s.chosen) j["chosen"] = index;
    j["solutions"].push_back(js);
    ++index;
  }
  const IkDiagnostics& d = s.result.diagnostics;
  j["count"] = s.result.solutions.size();
  if (d.truncated) j["truncated"] = true;
  if (!d.analytic) {
    j["iterations"] = d.iterations;
    j["restarts"] = d.restarts;
    j["position_error_m"] = d.position_error;
    j["orientation_error_rad"] = d.orientation_error;
  }
  if (!s.chosen) {
    j["error"] = s.choice_error;
    if (d.failure == IkFailure::OutOfReach) j["out_of_reach_by_m"] = d.out_of_reach_by;
  }
  return j;
}

}  // namespace pickplace::cli
