// GET /api/robot, POST /api/fk, POST /api/ik.
#include <fmt/format.h>

#include "pickplace/core/units.hpp"
#include "pickplace/formats/robot_file.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "studio/routes.hpp"

namespace pickplace::studio {
namespace {

const char* failureName(IkFailure failure) {
  switch (failure) {
    case IkFailure::None:
      return "none";
    case IkFailure::InvalidPose:
      return "invalid_pose";
    case IkFailure::OutOfReach:
      return "out_of_reach";
    case IkFailure::OrientationUnreachable:
      return "orientation_unreachable";
    case IkFailure::OutsideLimits:
      return "outside_limits";
    case IkFailure::NoConvergence:
      return "no_convergence";
  }
  return "unknown";
}

/// q from body["q"] (rad) or body["q_deg"] (deg); the model's home when neither is there.
ApiResult<JointVector> readJoints(const RobotEntry& robot, const nlohmann::json& body,
                                  const std::string& key, bool required) {
  if (body.contains(key)) return readJointVector(body[key], key);
  if (body.contains(key + "_deg")) {
    auto q = readJointVector(body[key + "_deg"], key + "_deg");
    if (!q) return q;
    return JointVector(*q * kDegToRad);
  }
  if (required) {
    return apiFail(
        kBadRequest,
        fmt::format("\"{}\" is missing: six joint values in rad (or \"{}_deg\")", key, key));
  }
  return robot.model.home();
}

}  // namespace

nlohmann::json robotJson(const RobotEntry& robot) {
  nlohmann::json j = pickplace::robotJson(robot.model);
  j["ik"] = {{"analytic", robot.ik.isAnalytic()}, {"why_not_analytic", robot.ik.whyNotAnalytic()}};
  j["builtin_robots"] = builtinRobotNames();
  return j;
}

ApiResult<nlohmann::json> fkRoute(const RobotEntry& robot, const nlohmann::json& body) {
  auto q = readJoints(robot, body, "q", true);
  if (!q) return tl::unexpected(q.error());
  const RobotModel& model = robot.model;
  const LinkFrames frames = linkFrames(model, *q);
  nlohmann::json j = poseJson(frames.tcp());
  j["q"] = vectorJson(*q);
  j["manipulability"] = manipulability(jacobian(frames));
  j["within_limits"] = model.withinLimits(*q);
  nlohmann::json outside = nlohmann::json::array();
  for (int i = 0; i < kDof; ++i) {
    if ((*q)[i] < model.limits(i).min || (*q)[i] > model.limits(i).max) outside.push_back(i + 1);
  }
  j["joints_outside_limits"] = outside;
  j["frames"] = nlohmann::json::array();
  for (const Pose& F : frames.X_W) j["frames"].push_back(matrixJson(F));
  j["axes"] = nlohmann::json::array();
  for (std::size_t i = 0; i < static_cast<std::size_t>(kDof); ++i) {
    j["axes"].push_back({{"point", vectorJson(frames.axis_point[i])},
                         {"direction", vectorJson(frames.axis_direction[i])}});
  }
  return j;
}

ApiResult<nlohmann::json> ikRoute(const RobotEntry& robot, const nlohmann::json& body) {
  if (!body.contains("pose")) {
    return apiFail(kBadRequest,
                   "\"pose\" is missing: {\"matrix\": 4x4} or {\"position\": [m], \"rpy\": [rad]}");
  }
  auto X = readPose(body["pose"], "pose");
  if (!X) return tl::unexpected(X.error());
  auto reference = readJoints(robot, body, "reference", false);
  if (!reference) return tl::unexpected(reference.error());

  const IkResult result = robot.ik.solveAll(*X, *reference);
  const IkDiagnostics& d = result.diagnostics;
  const IkSolution* nearest = nearestSolution(result, *reference);
  nlohmann::json j;
  j["pose"] = poseJson(*X);
  j["reference"] = vectorJson(*reference);
  j["analytic"] = robot.ik.isAnalytic();
  j["reachable"] = nearest != nullptr;
  j["failure"] = nearest != nullptr ? "none" : failureName(d.failure);
  if (nearest == nullptr) {
    j["message"] = result.describe();
    if (d.failure == IkFailure::OutOfReach) j["out_of_reach_by"] = d.out_of_reach_by;
    if (d.failure == IkFailure::OutsideLimits && d.limit_joint >= 0) {
      j["limit_joint"] = d.limit_joint + 1;
      j["limit_violation"] = d.limit_violation;
    }
  }
  j["solutions"] = nlohmann::json::array();
  int nearest_index = -1;
  int index = 0;
  for (const IkSolution& s : result) {
    if (&s == nearest) nearest_index = index;
    j["solutions"].push_back({{"q", vectorJson(s.q)},
                              {"branch", s.has_branch ? branchLabel(s.branch) : "numeric"},
                              {"within_limits", s.within_limits},
                              {"singularity",
                               {{"wrist", s.singularity.wrist},
                                {"shoulder", s.singularity.shoulder},
                                {"elbow", s.singularity.elbow}}}});
    ++index;
  }
  j["nearest"] = nearest_index >= 0 ? nlohmann::json(nearest_index) : nlohmann::json(nullptr);
  if (nearest != nullptr) {
    j["q"] = vectorJson(nearest->q);
    j["branch"] = nearest->has_branch ? branchLabel(nearest->branch) : "numeric";
  }
  if (!robot.ik.isAnalytic()) {
    j["iterations"] = d.iterations;
    j["position_error"] = d.position_error;
    j["orientation_error"] = d.orientation_error;
  }
  return j;
}

}  // namespace pickplace::studio
