// Issue 18: every input answered. Text checked for UTF-8 and quoted short; IK solutions verified
// by forward kinematics and absurd poses refused; caps on what a task file and a plan may ask
// for; the one CSV layout; the near-singular and plausibility warnings of the plan report.
#include <gtest/gtest.h>

#include <random>
#include <sstream>
#include <string>

#include "pickplace/core/rotation.hpp"
#include "pickplace/core/text.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/formats/plan_json.hpp"
#include "pickplace/formats/robot_file.hpp"
#include "pickplace/formats/task_file.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/kinematics/ik.hpp"
#include "pickplace/program/planner.hpp"
#include "plan_helpers.hpp"
#include "test_helpers.hpp"

namespace pickplace {
namespace {

TEST(Text, FindsTheFirstByteThatIsNotUtf8) {
  EXPECT_FALSE(firstInvalidUtf8("plain text, caf\xC3\xA9, \xE2\x82\xAC, \xF0\x9F\x98\x80"));
  EXPECT_EQ(firstInvalidUtf8("ab\xFF"
                             "cd"),
            2u);
  EXPECT_EQ(firstInvalidUtf8("ab\xC3"), 2u);            // cut short
  EXPECT_EQ(firstInvalidUtf8("\xC0\xAF"), 0u);          // overlong '/'
  EXPECT_EQ(firstInvalidUtf8("x\xED\xA0\x80"), 1u);     // a surrogate
  EXPECT_EQ(firstInvalidUtf8("\xF4\x90\x80\x80"), 0u);  // beyond U+10FFFF
  const TextPosition at = textPosition("one\ntw\xC3\xA9\xFF", 8);
  EXPECT_EQ(at.line, 2);
  EXPECT_EQ(at.column, 4);
}

TEST(Text, QuotesShortAndEscaped) {
  EXPECT_EQ(quoteInput("abc"), "abc");
  EXPECT_EQ(quoteInput("a\x1b[31mb\n\t\xFF"), "a\\x1B[31mb\\n\\t\\xFF");
  EXPECT_EQ(quoteInput("caf\xC3\xA9"), "caf\xC3\xA9");
  EXPECT_EQ(quoteInput("\xC2\x9B"), "\\u009B");  // a C1 control (CSI)
  const std::string long_text(2'500'000, 'x');
  const std::string quoted = quoteInput(long_text);
  EXPECT_LT(quoted.size(), 120u);
  EXPECT_EQ(quoted.substr(0, kMaxQuotedChars), std::string(kMaxQuotedChars, 'x'));
  EXPECT_NE(quoted.find("2500000 bytes"), std::string::npos);
}

TEST(InputBounds, TaskFileThatIsNotUtf8IsRefusedAtItsLineAndColumn) {
  auto file = parseTaskYaml(
      "robot: seed6r\nobjects:\n  - name: cu\xFF"
      "be\n",
      "t.yaml");
  ASSERT_FALSE(file);
  EXPECT_EQ(file.error().kind, ErrorKind::BadInput);
  EXPECT_EQ(file.error().location.line, 3);
  EXPECT_EQ(file.error().location.column, 13);
  EXPECT_NE(file.error().message.find("not UTF-8"), std::string::npos) << file.error().message;
  auto robot = parseRobotYaml("name: arm\xFE\n", "r.yaml");
  ASSERT_FALSE(robot);
  EXPECT_EQ(robot.error().location.line, 1);
}

TEST(InputBounds, MessagesQuoteAtMostEightyCharacters) {
  const std::string junk(100'000, 'q');
  auto file = parseTaskYaml("robot: seed6r\nhome: [0, 0, 0, 0, 0, " + junk + "]\n", "t.yaml");
  ASSERT_FALSE(file);
  EXPECT_LT(file.error().message.size(), 400u) << file.error().message.size();
}

TEST(IkVerification, AbsurdPosesAreRefusedNotSolved) {
  for (const char* name : {"seed6r", "puma560", "ur5"}) {
    const RobotModel model = test::robot(name);
    const IkSolver ik(model);
    for (const double x : {1e308, -1e300, 1e7}) {
      const IkResult r = ik.solveAll(poseFromXyzRpy(Vector3(x, 0, 0), Rpy{0, 0, 0}), model.home());
      EXPECT_TRUE(r.empty()) << name << " " << x;
      EXPECT_EQ(r.diagnostics.failure, IkFailure::InvalidPose) << name << " " << x;
      EXPECT_EQ(r.errorKind(), ErrorKind::BadInput);
      EXPECT_NE(r.describe().find("from the origin"), std::string::npos) << r.describe();
    }
  }
}

TEST(IkVerification, EverySolutionReproducesThePose) {
  std::mt19937_64 rng(18);
  for (const char* name : {"seed6r", "puma560", "ur5"}) {
    const RobotModel model = test::robot(name);
    const IkSolver ik(model);
    for (int n = 0; n < test::caseCount(200); ++n) {
      const JointVector q = test::randomConfiguration(model, rng);
      const Pose X = forwardKinematics(model, q);
      for (const IkSolution& s : ik.solveAll(X, model.home())) {
        EXPECT_TRUE(reproducesPose(model, s.q, X)) << name << " case " << n;
      }
    }
  }
  const RobotModel model = test::robot("seed6r");
  const Pose X = forwardKinematics(model, model.home());
  JointVector off = model.home();
  off[0] += 1e-3;
  EXPECT_TRUE(reproducesPose(model, model.home(), X));
  EXPECT_FALSE(reproducesPose(model, off, X));
  off[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(reproducesPose(model, off, X));
}

TEST(IkVerification, AToolAtAnAbsurdDistanceGivesNoSolution) {
  const RobotModel arm = test::robot("seed6r");
  Pose tool = Pose::Identity();
  tool.translation() = Vector3(0, 0, 1e308);
  auto model = arm.withFrames(arm.baseFrame(), tool);
  if (!model) GTEST_SKIP() << "the model refuses the tool: " << model.error().message;
  const IkSolver ik(*model);
  const Pose X = poseFromXyzRpy(Vector3(0.17, 0, 0), Rpy{kPi, 0, 0});
  for (const IkSolution& s : ik.solveAll(X, model->home())) {
    EXPECT_TRUE(reproducesPose(*model, s.q, X));
  }
  EXPECT_FALSE(ik.solveNearest(X, model->home()));
}

const std::string kCube = R"(
robot: seed6r
units: {length: mm, angle: deg}
home: [0, 0, 0, 0, 0, 0]
objects:
  - name: cube
    size: [20, 20, 20]
    at: {xyz: [170, 0, 0], rpy: [180, 0, 0]}
)";

void expectRefused(const std::string& text, const std::string& field, const std::string& words) {
  auto file = parseTaskYaml(text, "t.yaml");
  ASSERT_FALSE(file) << field;
  EXPECT_NE(file.error().message.find(field), std::string::npos) << file.error().message;
  EXPECT_NE(file.error().message.find(words), std::string::npos) << file.error().message;
  EXPECT_GT(file.error().location.line, 0) << file.error().message;
}

TEST(InputBounds, TaskFileCapsNameTheirField) {
  expectRefused(kCube + "program:\n  - wait: 1e5\n", "program[0].wait", "at most 3600 s");
  expectRefused(kCube + "motion:\n  gripper: {open: 1e308}\n", "motion.gripper.open",
                "at most 60 s");
  expectRefused(kCube + "program:\n  - grip: cube\n    duration: 61\n", "program[0].duration",
                "at most 60 s");
  const std::string pattern = R"(
robot: seed6r
units: {length: mm, angle: deg}
objects:
  - name: box
    size: [20, 20, 20]
    at: {xyz: [170, 0, 0], rpy: [180, 0, 0]}
    pattern: {rows: 1000, columns: 1000, layers: 1000, pitch: [1, 1, 1]}
)";
  expectRefused(pattern, "objects[0].pattern", "more than the 1000");
}

TEST(InputBounds, PositionsFartherThanTheIkAcceptsAreRefusedAtTheirLine) {
  expectRefused(kCube + "tasks:\n  - pick: cube\n    place: {xyz: [1e308, 0, 0]}\n",
                "tasks[0].place.xyz", "1e+308 mm is more than 1e+06 m from the origin");
  expectRefused(kCube + "tool: {xyz: [0, 0, -2e9]}\n", "tool.xyz", "from the origin");
  std::string robot_text = *builtinRobotYaml("seed6r");
  const std::string tool = "tool: {xyz: [0, 0, 0]";
  ASSERT_NE(robot_text.find(tool), std::string::npos);
  robot_text.replace(robot_text.find(tool), tool.size(), "tool: {xyz: [0, 0, 1e308]");
  auto robot = parseRobotYaml(robot_text, "r.yaml");
  ASSERT_FALSE(robot);
  EXPECT_NE(robot.error().message.find("tool.xyz: 1e+308 mm is more than"), std::string::npos)
      << robot.error().message;
  EXPECT_GT(robot.error().location.line, 0);
}

TEST(InputBounds, APlanOfTooManySamplesIsRefusedBeforeSampling) {
  const TaskFile task = test::parse(kCube + "motion: {dt: 0.0001}\nprogram:\n" +
                                    "  - wait: 3600\n  - wait: 3600\n  - wait: 3600\n");
  auto plan = planProgram(task);
  ASSERT_FALSE(plan);
  EXPECT_EQ(plan.error().kind, ErrorKind::Limit);
  EXPECT_EQ(plan.error().location.field, "motion.dt");
  EXPECT_NE(plan.error().message.find("more than the cap"), std::string::npos);
  PlanOptions options;
  options.dt = 1e-5;  // below the one range of motion.dt
  EXPECT_FALSE(planProgram(test::parse(kCube + "program:\n  - wait: 1\n"), options));
}

TEST(InputBounds, ALineTooSlowIsALimitErrorNotAnAbort) {
  const TaskFile task = test::parse(kCube + R"(
motion: {linear: {speed: 0.000001}}
tasks:
  - pick: cube
    place: {xyz: [0, 170, 0], rpy: [180, 0, 0]}
    approach: 50
)");
  auto plan = planProgram(task);
  ASSERT_FALSE(plan);
  EXPECT_EQ(plan.error().kind, ErrorKind::Limit) << plan.error().message;
}

TEST(CsvLayout, PlanAndTrajectoryShareOneLayoutWithAContinuousQuaternion) {
  const Plan plan = test::planOk(*defaultTask());
  const std::string csv = *planToCsv(plan);
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line,
            "t,q1,q2,q3,q4,q5,q6,qd1,qd2,qd3,qd4,qd5,qd6,qdd1,qdd2,qdd3,qdd4,qdd5,qdd6,tcp_x,"
            "tcp_y,tcp_z,tcp_qw,tcp_qx,tcp_qy,tcp_qz,gripper,stage");
  std::vector<double> previous;
  const PlanSamples samples(plan);
  size_t rows = 0;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 28u);
    EXPECT_EQ(v[27], samples.stage(rows));
    if (!previous.empty()) {
      double dot = 0;
      for (size_t i = 22; i < 26; ++i) dot += v[i] * previous[i];
      EXPECT_GT(dot, 0) << "row " << rows;  // no sign flip between neighbours
    } else {
      EXPECT_GE(v[22], 0);
    }
    previous = v;
    ++rows;
  }
  EXPECT_EQ(rows, samples.size());
}

TEST(PlanWarnings, ThePathNearASingularityIsNamedWithItsStageAndJoint) {
  const Plan plan = test::planOk(*defaultTask());
  ASSERT_LT(plan.report.min_manipulability, 1e-6);  // the issue's 3.5e-9 m^3
  bool found = false;
  for (const std::string& w : plan.report.warnings) {
    if (w.find("near a singularity") == std::string::npos) continue;
    found = true;
    EXPECT_NE(w.find("stage '"), std::string::npos) << w;
    EXPECT_NE(w.find("joint "), std::string::npos) << w;
    EXPECT_NE(w.find("m^3"), std::string::npos) << w;
  }
  EXPECT_TRUE(found);
}

TEST(PlanWarnings, AUnitSlipInTheSpeedIsSaid) {
  const std::string tasks = R"(
tasks:
  - pick: cube
    place: {xyz: [0, 170, 0], rpy: [180, 0, 0]}
    approach: 5
)";
  // 0.1 mm/s: meant as 0.1 m/s in a mm file. Short lines, so that it warns without the caps.
  const Plan slow =
      test::planOk(test::parse(kCube + "motion: {dt: 0.01, linear: {speed: 0.1}}" + tasks));
  bool said = false;
  for (const std::string& w : slow.report.warnings) {
    said = said || w.find("implausibly slow") != std::string::npos;
  }
  EXPECT_TRUE(said);
  const Plan fine =
      test::planOk(test::parse(kCube + "motion: {dt: 0.01, linear: {speed: 100}}" + tasks));
  for (const std::string& w : fine.report.warnings) {
    EXPECT_EQ(w.find("implausibly"), std::string::npos) << w;
  }
}

TEST(PlanWarnings, ASizeOrAToolThatLooksLikeAUnitSlipIsSaid) {
  const std::string tasks = R"(
tasks:
  - pick: cube
    place: {xyz: [0, 170, 0], rpy: [180, 0, 0]}
)";
  // A 0.02 mm cube (meant as 0.02 m): planned, with the warning.
  std::string tiny = kCube + tasks;
  tiny.replace(tiny.find("size: [20, 20, 20]"), 18, "size: [0.02, 0.02, 0.02]");
  const Plan plan = test::planOk(test::parse(tiny));
  bool said = false;
  for (const std::string& w : plan.report.warnings) {
    said = said || w.find("object 'cube' measures 0.02 mm") != std::string::npos;
  }
  EXPECT_TRUE(said);
  // A 5 m tool (5000 in a mm file, meant as 5 m? or 5 mm): out of reach, and the error says
  // the likely cause.
  auto far = planProgram(test::parse(kCube + "tool: {xyz: [0, 0, 5000]}\n" + tasks));
  ASSERT_FALSE(far);
  EXPECT_NE(far.error().message.find("out of reach"), std::string::npos) << far.error().message;
  EXPECT_NE(far.error().message.find("; note: the tool reaches 5000 mm from the flange"),
            std::string::npos)
      << far.error().message;
}

}  // namespace
}  // namespace pickplace
