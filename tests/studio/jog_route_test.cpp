// POST /api/jog and the task's tool and base in /api/ik and /api/fk: a step moves the TCP (the
// tool tip) by exactly one step along or about the chosen frame's axis, on the arm's branch; a
// step that leaves the limits or crosses a singularity stops and leaves the arm.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "default_studio.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/formats/robot_file.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/kinematics/ik.hpp"
#include "studio/studio.hpp"

namespace pickplace::studio {
namespace {

using nlohmann::json;

const Studio& studio() {
  return test::defaultStudio();
}

json post(const std::string& path, const json& body, int status = 200) {
  Request request;
  request.method = "POST";
  request.path = path;
  request.body = body.dump();
  const Response response = studio().handle(request);
  EXPECT_EQ(response.status, status) << response.body;
  return json::parse(response.body);
}

json matrixRows(const Pose& X) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r)
    rows.push_back({X.matrix()(r, 0), X.matrix()(r, 1), X.matrix()(r, 2), X.matrix()(r, 3)});
  return rows;
}

JointVector joints(const json& j) {
  JointVector q;
  for (int i = 0; i < kDof; ++i) q[i] = j[static_cast<std::size_t>(i)].get<double>();
  return q;
}

/// A 60 mm tool along the flange's z, turned 30 deg about it, and a base 100 mm up, turned
/// 90 deg about z: the frames of a task file.
Pose tool60() {
  Pose X = Pose::Identity();
  X.translation() = Vector3(0, 0, 0.06);
  X.linear() = Eigen::AngleAxisd(30 * kDegToRad, Vector3::UnitZ()).toRotationMatrix();
  return X;
}
Pose base90() {
  Pose X = Pose::Identity();
  X.translation() = Vector3(0.01, -0.02, 0.1);
  X.linear() = Eigen::AngleAxisd(90 * kDegToRad, Vector3::UnitZ()).toRotationMatrix();
  return X;
}

RobotModel taskRobot() {
  return *loadRobot("seed6r")->withFrames(base90(), tool60());
}

JointVector awayFromSingularities() {
  JointVector q;
  q << 0.3, 0.2, 1.2, 0.2, -0.7, 0.4;  // the elbow bent: every 10 mm step within reach
  return q;
}

json jogBody(const JointVector& q, const std::string& axis, const std::string& frame, double step) {
  return {{"q", std::vector<double>(q.data(), q.data() + kDof)},
          {"axis", axis},
          {"frame", frame},
          {"step", step},
          {"tool", {{"matrix", matrixRows(tool60())}}},
          {"base", {{"matrix", matrixRows(base90())}}}};
}

TEST(StudioJog, IkUsesTheTaskToolAndBase) {
  const RobotModel model = taskRobot();
  const JointVector q = awayFromSingularities();
  const Pose X = forwardKinematics(model, q);  // the tool tip in the world
  json body = {{"pose", {{"matrix", matrixRows(X)}}},
               {"reference", std::vector<double>(q.data(), q.data() + kDof)},
               {"tool", {{"matrix", matrixRows(tool60())}}},
               {"base", {{"matrix", matrixRows(base90())}}}};
  const json j = post("/api/ik", body);
  ASSERT_EQ(j["reachable"], true) << j;
  EXPECT_TRUE(forwardKinematics(model, joints(j["q"])).isApprox(X, 1e-9));
  EXPECT_LT((joints(j["q"]) - q).cwiseAbs().maxCoeff(), 1e-9);
  // Without the frames the same pose is the flange's: another configuration.
  body.erase("tool");
  body.erase("base");
  const json flange = post("/api/ik", body);
  EXPECT_TRUE(flange["reachable"] == false ||
              (joints(flange["q"]) - q).cwiseAbs().maxCoeff() > 1e-3)
      << flange;
}

TEST(StudioJog, EveryAxisInBothFramesMovesTheTcpByOneStep) {
  const RobotModel model = taskRobot();
  const JointVector q = awayFromSingularities();
  const Pose X = forwardKinematics(model, q);
  const Eigen::Matrix3d R_WB = base90().linear();
  for (const std::string frame : {"base", "tool"}) {
    for (const std::string sign : {"+", "-"}) {
      for (int k = 0; k < 3; ++k) {
        const double s = sign == "+" ? 1 : -1;
        const Vector3 e = Vector3::Unit(k) * s;
        const Eigen::Matrix3d R_frame = frame == "base" ? R_WB : X.linear();
        const std::string name(1, static_cast<char>('x' + k));
        // Along: 10 mm; orientation unchanged.
        const json along = post("/api/jog", jogBody(q, sign + name, frame, 0.01));
        ASSERT_EQ(along["moved"], true) << frame << sign << name << along;
        const Pose A = forwardKinematics(model, joints(along["q"]));
        EXPECT_TRUE(A.translation().isApprox(X.translation() + R_frame * e * 0.01, 1e-9))
            << frame << sign << name;
        EXPECT_TRUE(A.linear().isApprox(X.linear(), 1e-9)) << frame << sign << name;
        // About: 2 deg through the TCP; position unchanged.
        const double a = 2 * kDegToRad;
        const json about = post("/api/jog", jogBody(q, sign + "r" + name, frame, a));
        ASSERT_EQ(about["moved"], true) << frame << sign << "r" << name << about;
        const Pose B = forwardKinematics(model, joints(about["q"]));
        EXPECT_LT((B.translation() - X.translation()).norm(), 1e-9);
        const Eigen::Matrix3d expected =
            frame == "base"
                ? Eigen::Matrix3d(Eigen::AngleAxisd(a, R_WB * e).toRotationMatrix() * X.linear())
                : Eigen::Matrix3d(X.linear() * Eigen::AngleAxisd(a, e).toRotationMatrix());
        EXPECT_TRUE(B.linear().isApprox(expected, 1e-9)) << frame << sign << "r" << name;
        EXPECT_EQ(about["branch"], along["branch"]);
      }
    }
  }
}

TEST(StudioJog, AStepOverTheLimitOrOutOfReachStopsAndLeavesTheArm) {
  const JointVector q = awayFromSingularities();
  // 0.9 m along x in one step: beyond the arm's reach.
  const json far = post("/api/jog", jogBody(q, "+x", "base", 0.9));
  EXPECT_EQ(far["moved"], false);
  EXPECT_EQ(far["reason"], "unreachable") << far;
  EXPECT_LT((joints(far["q"]) - q).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NE(far["message"].get<std::string>().find("jog stopped"), std::string::npos);
}

TEST(StudioJog, AStepAcrossTheWristSingularityStops) {
  // seed6r's wrist is singular at q5 = ±90 deg (axes 4 and 6 in line: /api/ik's
  // singularity.wrist is 0 there). At q5 = 90.5 deg, a 2 deg turn about the tool's x or y one
  // way takes the wrist through it: the step stops; the other way moves on.
  JointVector q = awayFromSingularities();
  q[4] = 90.5 * kDegToRad;
  bool stopped = false;
  for (const char* axis : {"+ry", "-ry", "+rx", "-rx"}) {
    const json j = post("/api/jog", jogBody(q, axis, "tool", 2 * kDegToRad));
    if (j["moved"] == false) {
      EXPECT_EQ(j["reason"], "singularity") << j;
      EXPECT_LT((joints(j["q"]) - q).cwiseAbs().maxCoeff(), 1e-15);
      stopped = true;
    } else {
      // A step that moves keeps every joint turn small.
      EXPECT_LT((joints(j["q"]) - q).cwiseAbs().maxCoeff(), 20 * kDegToRad) << axis;
    }
  }
  EXPECT_TRUE(stopped);
}

TEST(StudioJog, BadRequests) {
  const JointVector q = awayFromSingularities();
  auto expect400 = [](const json& body, const std::string& needle) {
    const json j = post("/api/jog", body, 400);
    EXPECT_NE(j["error"].get<std::string>().find(needle), std::string::npos) << j;
  };
  expect400(json::object(), "\"q\" is missing");
  expect400(jogBody(q, "x", "base", 0.01), "axis 'x'");
  expect400(jogBody(q, "+w", "base", 0.01), "axis '+w'");
  expect400(jogBody(q, "+x", "flange", 0.01), "frame");
  expect400(jogBody(q, "+x", "base", 0), "step");
  expect400(jogBody(q, "+rx", "base", 4), "step");
  json bad_tool = jogBody(q, "+x", "base", 0.01);
  bad_tool["tool"] = {{"position", {0, 0}}};
  expect400(bad_tool, "tool.position");
}

}  // namespace
}  // namespace pickplace::studio
