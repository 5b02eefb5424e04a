// POST /api/jog (a Cartesian jog step of the TCP on the arm's IK branch) and the task frames of
// a kinematics request (the task's tool and base, as the planner uses them).
#include <fmt/format.h>
#include <Eigen/Geometry>
#include <cmath>

#include "pickplace/core/units.hpp"
#include "pickplace/formats/json.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "studio/routes.hpp"

namespace pickplace::studio {
namespace {

/// A jog step must not turn any joint by more than this [rad]: a larger turn for one small
/// Cartesian step means the branch's solution jumped, i.e. the step crosses a singularity.
constexpr double kMaxJointTurnPerStep = 20 * kDegToRad;
/// A step is solved in this many parts (each may turn a joint by 1/kSubsteps of the above,
/// plus its share of a rotation step).
constexpr int kSubsteps = 8;
/// A step that ends nearer than these to a singularity, and nearer than it started, stops.
constexpr double kWristNear = 0.01;     // |sin| of the angle between axes 4 and 6 (~0.6 deg)
constexpr double kElbowNear = 0.01;     // |sin| of the elbow angle from stretched/folded
constexpr double kShoulderNear = 1e-3;  // m, the wrist centre from axis 1

struct JogAxis {
  bool rotation = false;
  int index = 0;  // 0, 1, 2 = x, y, z
  double sign = 1;
};

ApiResult<JogAxis> readAxis(const nlohmann::json& body) {
  if (!body.contains("axis") || !body["axis"].is_string()) {
    return apiFail(kBadRequest, "\"axis\" is missing: one of +x -x +y -y +z -z +rx ... -rz");
  }
  const std::string text = body["axis"].get<std::string>();
  JogAxis axis;
  std::string rest = text;
  if (rest.size() >= 2 && (rest[0] == '+' || rest[0] == '-')) {
    axis.sign = rest[0] == '-' ? -1 : 1;
    rest = rest.substr(1);
  } else {
    rest.clear();
  }
  if (rest.size() == 2 && rest[0] == 'r') {
    axis.rotation = true;
    rest = rest.substr(1);
  }
  if (rest.size() != 1 || rest[0] < 'x' || rest[0] > 'z') {
    return apiFail(kBadRequest,
                   fmt::format("axis '{}': expected one of +x -x +y -y +z -z +rx ... -rz", text));
  }
  axis.index = rest[0] - 'x';
  return axis;
}

/// The TCP pose one step from X: along or about an axis of the base frame (through the TCP for
/// a rotation) or of the tool frame.
Pose steppedPose(const Pose& X, const Pose& X_WB, bool tool_frame, const JogAxis& axis,
                 double step) {
  const Vector3 e = Vector3::Unit(axis.index) * axis.sign;
  Pose next = X;
  if (tool_frame) {
    if (axis.rotation) {
      next.linear() = X.linear() * Eigen::AngleAxisd(step, e).toRotationMatrix();
    } else {
      next.translation() += X.linear() * e * step;
    }
  } else {
    const Vector3 e_W = X_WB.linear() * e;
    if (axis.rotation) {
      next.linear() = Eigen::AngleAxisd(step, e_W).toRotationMatrix() * X.linear();
    } else {
      next.translation() += e_W * step;
    }
  }
  return next;
}

/// Which singularity a solution is near to, nearer than `from` is ("" when none).
std::string nearSingularity(const SingularityDistances& to, const SingularityDistances& from) {
  if (to.wrist < kWristNear && to.wrist < from.wrist) return "wrist";
  if (to.elbow < kElbowNear && to.elbow < from.elbow) return "elbow";
  if (to.shoulder < kShoulderNear && to.shoulder < from.shoulder) return "shoulder";
  return "";
}

nlohmann::json stopped(const JointVector& q, const Pose& X, const std::string& reason,
                       const std::string& message) {
  return {{"moved", false},
          {"q", vectorJson(q)},
          {"tcp", poseJson(X)},
          {"reason", reason},
          {"message", message}};
}

}  // namespace

ApiResult<std::shared_ptr<const RobotEntry>> withRequestFrames(
    std::shared_ptr<const RobotEntry> robot, const nlohmann::json& body) {
  if (!body.contains("tool") && !body.contains("base")) return robot;
  Pose X_WB = robot->model.baseFrame();
  Pose X_FT = robot->model.toolFrame();
  if (body.contains("base")) {
    auto base = readPose(body["base"], "base");
    if (!base) return tl::unexpected(base.error());
    X_WB = *base;
  }
  if (body.contains("tool")) {
    auto tool = readPose(body["tool"], "tool");
    if (!tool) return tl::unexpected(tool.error());
    X_FT = *tool;
  }
  auto model = robot->model.withFrames(X_WB, X_FT);
  if (!model) return apiFail(kBadRequest, model.error());
  return std::make_shared<const RobotEntry>(std::move(*model));
}

ApiResult<nlohmann::json> jogRoute(const RobotEntry& robot, const nlohmann::json& body) {
  if (!body.contains("q")) return apiFail(kBadRequest, "\"q\" is missing: six joint values in rad");
  auto q = readJointVector(body["q"], "q");
  if (!q) return tl::unexpected(q.error());
  auto axis = readAxis(body);
  if (!axis) return tl::unexpected(axis.error());
  std::string frame = "base";
  if (body.contains("frame")) {
    if (!body["frame"].is_string() || (body["frame"] != "base" && body["frame"] != "tool")) {
      return apiFail(kBadRequest, "frame: expected \"base\" or \"tool\"");
    }
    frame = body["frame"].get<std::string>();
  }
  if (!body.contains("step")) {
    return apiFail(kBadRequest, "\"step\" is missing: m for x, y, z; rad for rx, ry, rz");
  }
  auto step = readNumber(body["step"], "step");
  if (!step) return tl::unexpected(step.error());
  if (*step <= 0 || *step > (axis->rotation ? kPi : 1.0)) {
    return apiFail(kBadRequest, fmt::format("step: must lie in (0, {}], got {}",
                                            axis->rotation ? "pi rad" : "1 m", *step));
  }

  const RobotModel& model = robot.model;
  const Pose X = linkFrames(model, *q).tcp();
  // The arm's branch: of the solutions of its own TCP pose, the one nearest to q.
  const IkResult here = robot.ik.solveAll(X, *q);
  const IkSolution* current = nullptr;
  double best = INFINITY;
  for (const IkSolution& s : here) {
    const double d = jointDistance(s.q, *q);
    if (d < best) best = d, current = &s;
  }
  // The step is followed in kSubsteps parts, each solved on the branch from the last: a
  // singularity between the step's ends (a 2 deg turn that takes the wrist through stretched)
  // is seen where it is crossed, not only where the step ends.
  const double rotation = axis->rotation ? *step : 0.0;
  const double max_turn = (kMaxJointTurnPerStep + rotation) / kSubsteps;
  JointVector at = *q;
  Result<IkSolution> next = fail("no step");
  for (int k = 1; k <= kSubsteps; ++k) {
    const double part = *step * k / kSubsteps;
    const Pose target = steppedPose(X, model.baseFrame(), frame == "tool", *axis, part);
    next = current != nullptr && current->has_branch
               ? robot.ik.solveBranch(target, current->branch, at)
               : robot.ik.solveNearest(target, at);
    if (!next) {
      const ErrorKind kind = next.error().kind;
      return stopped(*q, X, kind == ErrorKind::Limit ? "limit" : "unreachable",
                     fmt::format("jog stopped: {}", next.error().message));
    }
    // The largest joint turn of the part: a jump of the branch's solution is a crossed
    // singularity.
    int joint = 0;
    const JointVector turn = (next->q - at).cwiseAbs();
    const double largest = turn.maxCoeff(&joint);
    if (largest > max_turn) {
      return stopped(*q, X, "singularity",
                     fmt::format("jog stopped: the step would turn joint {} by {:.1f} deg over "
                                 "{:.2g} of it: it crosses a singularity",
                                 joint + 1, largest * kRadToDeg, 1.0 / kSubsteps));
    }
    if (current != nullptr && next->has_branch) {
      const std::string near = nearSingularity(next->singularity, current->singularity);
      if (!near.empty()) {
        return stopped(*q, X, "singularity",
                       fmt::format("jog stopped: the step would bring the arm to the {} "
                                   "singularity",
                                   near));
      }
    }
    at = next->q;
  }
  const Pose reached = linkFrames(model, next->q).tcp();
  return nlohmann::json{{"moved", true},
                        {"q", vectorJson(next->q)},
                        {"tcp", poseJson(reached)},
                        {"branch", next->has_branch ? branchLabel(next->branch) : "numeric"},
                        {"manipulability", manipulability(jacobian(linkFrames(model, next->q)))}};
}

}  // namespace pickplace::studio
