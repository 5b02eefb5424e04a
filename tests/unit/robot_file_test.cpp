#include "pickplace/formats/robot_file.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "pickplace/core/units.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"

namespace pickplace {
namespace {

// A minimal valid file; each error test breaks one thing in it.
std::string validRobot() {
  return R"(name: test
units: {length: mm, angle: deg}
convention: modified
joints:
  - {alpha: 0, a: 0, d: 60, min: -180, max: 180, max_velocity: 90, max_acceleration: 180, max_jerk: 900}
  - {alpha: -90, a: 0, d: 0, offset: -90, min: -180, max: 180, max_velocity: 90, max_acceleration: 180, max_jerk: 900}
  - {alpha: 0, a: 150, d: 0, offset: -90, min: -180, max: 180, max_velocity: 90, max_acceleration: 180, max_jerk: 900}
  - {alpha: -90, a: 70, d: 130, min: -180, max: 180, max_velocity: 90, max_acceleration: 180, max_jerk: 900}
  - {alpha: 90, a: 0, d: 0, offset: 90, min: -180, max: 180, max_velocity: 90, max_acceleration: 180, max_jerk: 900}
  - {alpha: -90, a: 0, d: 90, min: -360, max: 360, max_velocity: 90, max_acceleration: 180, max_jerk: 900}
)";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("test text not found: " + from);
  return text.replace(at, from.size(), to);
}

std::string errorOf(const std::string& text) {
  auto model = parseRobotYaml(text, "test.yaml");
  if (model) return "no error";
  return model.error().message;
}

TEST(RobotFile, ValidFileLoadsInSi) {
  auto model = parseRobotYaml(validRobot(), "test.yaml");
  ASSERT_TRUE(model) << model.error().message;
  EXPECT_DOUBLE_EQ(model->dh(0).d, 0.060);
  EXPECT_DOUBLE_EQ(model->dh(1).alpha, -kPi / 2);
  EXPECT_DOUBLE_EQ(model->limits(0).max_velocity, 90 * kDegToRad);
  EXPECT_EQ(model->joint(2).name, "j3");
  EXPECT_TRUE(model->home().isZero());
}

TEST(RobotFile, MetresAndRadians) {
  std::string text =
      replaced(validRobot(), "units: {length: mm, angle: deg}", "units: {length: m, angle: rad}");
  text = replaced(text, "d: 60, min: -180, max: 180", "d: 0.06, min: -3, max: 3");
  auto model = parseRobotYaml(text, "test.yaml");
  ASSERT_TRUE(model) << model.error().message;
  EXPECT_DOUBLE_EQ(model->dh(0).d, 0.06);
  EXPECT_DOUBLE_EQ(model->limits(0).max, 3.0);
}

TEST(RobotFile, UnknownKeyNamesLineAndSuggests) {
  const std::string message = errorOf(replaced(validRobot(), "convention:", "conventoin:"));
  EXPECT_NE(message.find("test.yaml:3:1"), std::string::npos) << message;
  EXPECT_NE(message.find("unknown key 'conventoin'"), std::string::npos) << message;
  EXPECT_NE(message.find("did you mean 'convention'"), std::string::npos) << message;
}

TEST(RobotFile, NotANumberNamesJointAndField) {
  const std::string message = errorOf(replaced(validRobot(), "a: 150", "a: abc"));
  EXPECT_NE(message.find("test.yaml:7:"), std::string::npos) << message;
  EXPECT_NE(message.find("joints[2].a"), std::string::npos) << message;
  EXPECT_NE(message.find("expected a number, got 'abc'"), std::string::npos) << message;
}

TEST(RobotFile, NanIsRefused) {
  const std::string message = errorOf(replaced(validRobot(), "d: 130", "d: nan"));
  EXPECT_NE(message.find("joints[3].d"), std::string::npos) << message;
  EXPECT_NE(message.find("not finite"), std::string::npos) << message;
}

TEST(RobotFile, MinGreaterThanMax) {
  const std::string message =
      errorOf(replaced(validRobot(), "d: 90, min: -360, max: 360", "d: 90, min: 10, max: -10"));
  EXPECT_NE(message.find("joints[5].min"), std::string::npos) << message;
  EXPECT_NE(message.find("greater than max"), std::string::npos) << message;
}

TEST(RobotFile, NonPositiveLimit) {
  const std::string message =
      errorOf(replaced(validRobot(), "d: 60, min: -180, max: 180, max_velocity: 90",
                       "d: 60, min: -180, max: 180, max_velocity: 0"));
  EXPECT_NE(message.find("joints[0].max_velocity"), std::string::npos) << message;
  EXPECT_NE(message.find("must be > 0"), std::string::npos) << message;
}

TEST(RobotFile, MissingField) {
  const std::string message =
      errorOf(replaced(validRobot(), ", max_jerk: 900}\n  - {alpha: -90, a: 0, d: 0",
                       "}\n  - {alpha: -90, a: 0, d: 0"));
  EXPECT_NE(message.find("joints[0].max_jerk: missing"), std::string::npos) << message;
}

TEST(RobotFile, BadUnitsAndConvention) {
  EXPECT_NE(
      errorOf(replaced(validRobot(), "length: mm", "length: inch")).find("'inch' is not mm or m"),
      std::string::npos);
  EXPECT_NE(
      errorOf(replaced(validRobot(), "angle: deg", "angle: grad")).find("'grad' is not deg or rad"),
      std::string::npos);
  EXPECT_NE(errorOf(replaced(validRobot(), "convention: modified", "convention: dh"))
                .find("is not 'modified' or 'standard'"),
            std::string::npos);
}

TEST(RobotFile, WrongJointCount) {
  const std::string text =
      validRobot().substr(0, validRobot().rfind("  - {alpha: -90, a: 0, d: 90"));
  EXPECT_NE(errorOf(text).find("expected 6 joints, got 5"), std::string::npos) << errorOf(text);
}

TEST(RobotFile, SyntaxErrorHasLine) {
  const std::string message = errorOf(replaced(validRobot(), "joints:", "joints: [\n"));
  EXPECT_NE(message.find("test.yaml:"), std::string::npos) << message;
  EXPECT_NE(message, "no error");
}

TEST(RobotFile, NamedPoseOutsideLimits) {
  const std::string message = errorOf(validRobot() + "poses:\n  home: [0, 0, 0, 0, 200, 0]\n");
  EXPECT_NE(message.find("pose home"), std::string::npos) << message;
  EXPECT_NE(message.find("joint 5"), std::string::npos) << message;
}

TEST(RobotFile, NamedPoseOutsideLimitsNamesItsLineAndValue) {
  auto model = parseRobotYaml(validRobot() + "poses:\n  home: [0, 0, 0, 0, 200, 0]\n", "test.yaml");
  ASSERT_FALSE(model);
  EXPECT_EQ(model.error().message,
            "test.yaml:12:22: poses.home[4]: pose home: joint 5 (j5) at 200 deg is outside its "
            "limits [-180, 180] deg");
  EXPECT_EQ(model.error().location.line, 12);
  EXPECT_EQ(model.error().location.field, "poses.home[4]");
}

TEST(RobotFile, DefaultHomeOutsideLimitsPointsAtTheLimit) {
  // Joint 1 from 10 deg: the default home (every joint at 0) is outside; the limit is to blame.
  auto model =
      parseRobotYaml(replaced(validRobot(), "d: 60, min: -180", "d: 60, min: 10"), "test.yaml");
  ASSERT_FALSE(model);
  EXPECT_EQ(model.error().message,
            "test.yaml:5:34: joints[0].min: pose home (every joint at 0: poses names no home): "
            "joint 1 (j1) at 0 deg is outside its limits [10, 180] deg");
  // With a home within the limits the file is fine.
  EXPECT_TRUE(parseRobotYaml(replaced(validRobot(), "d: 60, min: -180", "d: 60, min: 10") +
                                 "poses:\n  home: [20, 0, 0, 0, 0, 0]\n",
                             "test.yaml"));
}

TEST(RobotFile, MissingNameAndConventionHaveALine) {
  auto model = parseRobotYaml(replaced(validRobot(), "name: test\n", ""), "test.yaml");
  ASSERT_FALSE(model);
  EXPECT_EQ(model.error().message, "test.yaml:1:1: name: missing");
  model = parseRobotYaml("# a robot\n" + replaced(validRobot(), "convention: modified\n", ""),
                         "test.yaml");
  ASSERT_FALSE(model);
  EXPECT_EQ(model.error().message, "test.yaml:2:1: convention: missing");
  EXPECT_EQ(model.error().location.field, "convention");
}

TEST(RobotFile, ToolAndBaseFrames) {
  auto model = parseRobotYaml(
      validRobot() + "base: {xyz: [0, 0, 100]}\ntool: {xyz: [0, 0, 40], rpy: [0, 0, 90]}\n",
      "test.yaml");
  ASSERT_TRUE(model) << model.error().message;
  EXPECT_NEAR(model->baseFrame().translation().z(), 0.1, 1e-15);
  EXPECT_NEAR(model->toolFrame().translation().z(), 0.04, 1e-15);
  const Pose X = forwardKinematics(*model, JointVector::Zero());
  // Home flange of the report's arm at (20, 0, 340) mm, x6 pointing down: TCP 40 mm beyond along z6
  // = +x.
  EXPECT_NEAR(X.translation().x(), 0.060, 1e-12);
  EXPECT_NEAR(X.translation().z(), 0.440, 1e-12);
}

TEST(RobotFile, MissingFileAndUnknownRobot) {
  auto missing = loadRobot("/nonexistent/robot.yaml");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("/nonexistent/robot.yaml: cannot open"),
            std::string::npos);
  auto unknown = loadRobot("nosuchrobot");
  ASSERT_FALSE(unknown);
  EXPECT_NE(unknown.error().message.find("unknown robot 'nosuchrobot'"), std::string::npos);
  EXPECT_NE(unknown.error().message.find("seed6r"), std::string::npos);
}

TEST(RobotFile, BuiltinsAllLoad) {
  const auto names = builtinRobotNames();
  EXPECT_GE(names.size(), 3u);
  for (const auto& name : names) {
    auto model = loadRobot(name);
    EXPECT_TRUE(model) << name << ": " << model.error().message;
  }
}

TEST(RobotModel, ValidationNamesJointAndField) {
  RobotSpec spec = loadRobot("seed6r")->spec();
  spec.joints[2].limits.max_acceleration = -1;
  auto model = RobotModel::create(spec);
  ASSERT_FALSE(model);
  EXPECT_NE(model.error().message.find("joint 3 (j3): max_acceleration must be > 0"),
            std::string::npos)
      << model.error().message;
  spec = loadRobot("seed6r")->spec();
  spec.joints[0].dh.d = std::nan("");
  model = RobotModel::create(spec);
  ASSERT_FALSE(model);
  EXPECT_NE(model.error().message.find("joint 1 (j1): d must be a finite number"),
            std::string::npos)
      << model.error().message;
  spec = loadRobot("seed6r")->spec();
  spec.joints[4].limits.min = 1;
  spec.joints[4].limits.max = 0;
  model = RobotModel::create(spec);
  ASSERT_FALSE(model);
  EXPECT_NE(model.error().message.find("joint 5 (j5): min"), std::string::npos)
      << model.error().message;
}

TEST(RobotModel, Seed6rLimitsContainTheReportsIkChecks) {
  const RobotModel model = *loadRobot("seed6r");
  const double checks[4][6] = {{-2.3939, -0.0103, -1.0029, 0.5358, -1.7353, 2.8887},
                               {1.2946, -2.9416, -1.4016, -2.8515, -2.5313, 2.0323},
                               {1.2241, -1.1492, 2.8288, -2.9252, -0.3849, -0.7442},
                               {1.1230, 1.6194, 1.5276, -0.6772, 0.9769, -2.0660}};
  for (const auto& row : checks)
    EXPECT_TRUE(model.withinLimits(Eigen::Map<const JointVector>(row)));
}

}  // namespace
}  // namespace pickplace
