// Programs out (formats/export.hpp): every exported program read back as its controller would
// (export_readers.hpp) against the plan it came from: every target is the plan's stage end to
// 1e-6 (joints of joint moves, the TCP with the task's tool of lines), in the controller's joint
// convention and base frame; every speed and acceleration is the plan's; the gripper's outputs
// sit between the right moves. The JointTrajectory holds every sample, the last at the cycle time.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "export_readers.hpp"
#include "formats/export_program.hpp"
#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/formats/atomic_file.hpp"
#include "pickplace/formats/export.hpp"
#include "pickplace/formats/robot_file.hpp"
#include "pickplace/formats/task_file.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/program/planner.hpp"

namespace pickplace {
namespace {

using test::ProgramOp;
using test::ReadProgram;

constexpr double kTol = 1e-6;

template <class T>
const T& at(const std::vector<T>& v, int i) {
  return v[static_cast<size_t>(i)];
}

Plan planOf(const std::string& yaml, const TaskReadOptions& options = {}) {
  auto task = parseTaskYaml(yaml, "t.yaml", options);
  if (!task) throw std::runtime_error(task.error().message);
  auto plan = planProgram(*task);
  if (!plan) throw std::runtime_error(plan.error().message);
  return std::move(*plan);
}

Plan planFile(const std::string& path) {
  auto task = loadTaskFile(path);
  if (!task) throw std::runtime_error(task.error().message);
  auto plan = planProgram(*task);
  if (!plan) throw std::runtime_error(plan.error().message);
  return std::move(*plan);
}

ExportedProgram exportOk(const Plan& plan, ExportFormat format, const std::string& name = "prog") {
  ExportOptions options;
  options.program_name = name;
  auto exported = exportProgram(plan, format, options);
  if (!exported) throw std::runtime_error(exported.error().message);
  return std::move(*exported);
}

ReadProgram readBack(const ExportedProgram& exported, ExportFormat format) {
  switch (format) {
    case ExportFormat::Urscript:
      return test::readUrscript(exported.files.at(0).text);
    case ExportFormat::Rapid:
      return test::readRapid(exported.files.at(0).text);
    case ExportFormat::Krl:
      return test::readKrl(exported.files.at(0).text, exported.files.at(1).text);
    case ExportFormat::JointTrajectory:
      break;
  }
  throw std::runtime_error("no reader");
}

/// The robot file's convention for the format, worked out here from its fields alone.
struct Expected {
  ControllerConvention c;
  JointVector joints(const JointVector& q) const {
    JointVector out;
    for (int i = 0; i < kDof; ++i) out[i] = c.sign[static_cast<size_t>(i)] * q[i] + c.zero[i];
    return out;
  }
  Pose tcp(const Plan& plan, const Pose& X_WT) const {
    return c.X_BC.inverse() * plan.task.robot.baseFrame().inverse() * X_WT;
  }
  Pose tool(const Plan& plan) const { return c.X_FE.inverse() * plan.task.robot.toolFrame(); }
};

Expected expectedFor(const Plan& plan, ExportFormat format) {
  const auto& all = plan.task.robot.spec().controllers;
  const auto it = all.find(std::string(exportFormatName(format)));
  return {it == all.end() ? ControllerConvention{} : it->second};
}

void expectNear(double actual, double expected, const std::string& what) {
  EXPECT_NEAR(actual, expected, kTol * std::max(1.0, std::abs(expected))) << what;
}

void expectJoints(const JointVector& actual, const JointVector& expected, const std::string& what) {
  EXPECT_LE((actual - expected).cwiseAbs().maxCoeff(), kTol)
      << what << "\n got " << actual.transpose() << "\nwant " << expected.transpose();
}

void expectPose(const Pose& actual, const Pose& expected, const std::string& what) {
  EXPECT_LE((actual.translation() - expected.translation()).norm(), kTol) << what;
  EXPECT_LE(rotationAngleBetween(actual.linear(), expected.linear()), kTol) << what;
}

/// The planned joint move of a stage and the peak speed and acceleration of its joint that
/// moves farthest (UR's leading axis), and how closely the export must give them: exactly for a
/// profile; for a routed path (timed as one path, no profile per joint) its peaks sampled every
/// 0.1 ms against the export's from the plan's 1 ms samples.
struct LeadingPeaks {
  double velocity = 0, acceleration = 0, tolerance = kTol;
};
LeadingPeaks leadingPeaks(const Plan& plan, const Stage& stage) {
  // A quarter in: a blend (a zone) takes at most half of a move.
  const int index = plan.trajectory.segmentAt(stage.start_s + 0.25 * stage.duration());
  const auto& motion = at(plan.trajectory.segments(), index).motion;
  if (const auto* path = std::get_if<std::shared_ptr<const PathMove>>(&motion)) {
    const PathMove& m = **path;
    Eigen::Index farthest = 0;
    (m.end() - m.start()).cwiseAbs().maxCoeff(&farthest);
    LeadingPeaks peaks{0, 0, 2e-3};
    for (double t = 0; t <= m.duration(); t += 1e-4) {
      const JointState st = m.at(t);
      peaks.velocity = std::max(peaks.velocity, std::abs(st.qd[farthest]));
      peaks.acceleration = std::max(peaks.acceleration, std::abs(st.qdd[farthest]));
    }
    return peaks;
  }
  const auto& move = *std::get<std::shared_ptr<const JointMove>>(motion);
  int farthest = 0;
  for (int i = 1; i < kDof; ++i) {
    const auto d = [&](int j) {
      return std::abs(move.joints[static_cast<size_t>(j)].endPosition() -
                      move.joints[static_cast<size_t>(j)].startPosition());
    };
    if (d(i) > d(farthest)) farthest = i;
  }
  const ProfilePeaks peaks = move.joints[static_cast<size_t>(farthest)].peaks();
  return {peaks.velocity, peaks.acceleration, kTol};
}

/// The speeds in force at a move, as the plan has them.
void expectSpeeds(const Plan& plan, ExportFormat format, const ProgramOp& op, int stage_index) {
  const std::string where = stage_index < 0 ? "the start move"
                                            : fmt::format("stage {} ({})", stage_index + 1,
                                                          at(plan.stages, stage_index).name);
  const bool joint = op.kind == ProgramOp::Kind::JointMove;
  const double s =
      stage_index < 0 ? plan.task.motion.joint.speed : at(plan.steps, stage_index).joint.speed;
  const auto& p = op.params;
  // The zone radius the plan rounds the move's end point with; 0 at a fine point.
  const Stage* stage = stage_index < 0 ? nullptr : &at(plan.stages, stage_index);
  const double zone = stage != nullptr && stage->blend ? stage->zone_m : 0.0;
  switch (format) {
    case ExportFormat::Urscript:
      if (joint && stage_index < 0) {
        expectNear(p.at("v"), s * plan.task.robot.maxVelocities().minCoeff(), where + ": v");
        expectNear(p.at("a"), s * s * plan.task.robot.maxAccelerations().minCoeff(), where);
      } else if (joint) {
        const LeadingPeaks peaks = leadingPeaks(plan, at(plan.stages, stage_index));
        EXPECT_NEAR(p.at("v"), peaks.velocity, peaks.tolerance * std::max(1.0, peaks.velocity))
            << where << ": v";
        EXPECT_NEAR(p.at("a"), peaks.acceleration,
                    peaks.tolerance * std::max(1.0, peaks.acceleration))
            << where << ": a";
      } else {
        expectNear(p.at("v"), at(plan.steps, stage_index).linear.speed, where + ": v");
        expectNear(p.at("a"), at(plan.steps, stage_index).linear.acceleration, where + ": a");
      }
      expectNear(p.at("r"), zone, where + ": r");
      break;
    case ExportFormat::Rapid:
      if (joint) {
        if (stage_index >= 0) expectNear(p.at("T"), at(plan.stages, stage_index).duration(), where);
      } else {
        const LinearMotion& linear = at(plan.steps, stage_index).linear;
        expectNear(p.at("v_tcp"), linear.speed, where + ": v_tcp");
        expectNear(p.at("v_ori"), linear.rotation_speed, where + ": v_ori");
        expectNear(p.at("acc"), linear.acceleration, where + ": AccMax");
        expectNear(p.at("decel"), linear.acceleration, where + ": DecelMax");
      }
      expectNear(p.at("zone"), zone, where + ": zone");
      break;
    case ExportFormat::Krl:
      if (joint) {
        for (int i = 1; i <= kDof; ++i) {
          expectNear(p.at(fmt::format("vel_axis{}", i)), std::round(100 * s) / 100, where);
          expectNear(p.at(fmt::format("acc_axis{}", i)), std::round(100 * s * s) / 100, where);
        }
      } else {
        const LinearMotion& linear = at(plan.steps, stage_index).linear;
        expectNear(p.at("vel_cp"), linear.speed, where + ": $VEL.CP");
        expectNear(p.at("acc_cp"), linear.acceleration, where + ": $ACC.CP");
        expectNear(p.at("vel_ori1"), linear.rotation_speed, where + ": $VEL.ORI1");
        expectNear(p.at("vel_ori2"), linear.rotation_speed, where + ": $VEL.ORI2");
      }
      EXPECT_EQ(p.at("approximated"), zone > 0 ? 1 : 0) << where << ": C_DIS";
      if (zone > 0) expectNear(p.at("cdis"), zone, where + ": $APO.CDIS");
      break;
    case ExportFormat::JointTrajectory:
      break;
  }
}

/// The stages that move (a joint move or a line that takes time), in order.
std::vector<int> movingStages(const Plan& plan) {
  std::vector<int> out;
  for (size_t i = 0; i < plan.stages.size(); ++i) {
    const Stage& s = plan.stages[i];
    if ((s.kind == StageKind::Ptp || s.kind == StageKind::Lin) && s.duration() > 0) {
      out.push_back(static_cast<int>(i));
    }
  }
  return out;
}

/// Everything the program says against the plan.
/// Where a moving stage's own move ends: its last sample at a fine point; where the plan blends
/// it into the next stage (a zone), the end of its segment (the corner; the samples there are on
/// the rounded path, which the controller rounds on its own).
JointVector targetOf(const Plan& plan, const Stage& stage) {
  if (!stage.blend) return PlanSamples(plan)[static_cast<size_t>(stage.last_sample)].q;
  for (const Segment& segment : plan.trajectory.segments()) {
    if (segment.label == stage.name && std::abs(segment.start_time - stage.start_s) < 1e-9) {
      return segment.at(segment.duration).q;
    }
  }
  ADD_FAILURE() << stage.name << ": no segment of its own";
  return JointVector::Zero();
}

void expectFaithful(const Plan& plan, ExportFormat format, const ReadProgram& program,
                    int close_output, std::optional<int> open_output = std::nullopt) {
  const Expected expected = expectedFor(plan, format);
  const std::vector<int> stages = movingStages(plan);
  const auto moves = program.moves();
  ASSERT_EQ(moves.size(), stages.size() + 1) << "the start move and one move per moving stage";
  ASSERT_EQ(moves[0]->kind, ProgramOp::Kind::JointMove);
  expectJoints(moves[0]->q, expected.joints(PlanSamples(plan).front().q), "the start move");
  expectSpeeds(plan, format, *moves[0], -1);
  std::map<const ProgramOp*, int> stage_of;
  for (size_t k = 0; k < stages.size(); ++k) {
    const int i = stages[k];
    const Stage& stage = plan.stages[static_cast<size_t>(i)];
    const ProgramOp& op = *moves[k + 1];
    stage_of[&op] = i;
    const std::string where = fmt::format("stage {} ({})", i + 1, stage.name);
    const JointVector target = targetOf(plan, stage);
    if (stage.kind == StageKind::Ptp) {
      ASSERT_EQ(op.kind, ProgramOp::Kind::JointMove) << where;
      expectJoints(op.q, expected.joints(target), where);
    } else {
      ASSERT_EQ(op.kind, ProgramOp::Kind::LineMove) << where;
      expectPose(op.X, expected.tcp(plan, forwardKinematics(plan.task.robot, target)), where);
    }
    expectSpeeds(plan, format, op, i);
  }
  expectPose(program.tool, expected.tool(plan), "the tool");

  // Every gripper stage: its outputs and its pause after the last move before it and before
  // the first move after it; nothing else switches outputs.
  int gripper_stages = 0;
  for (size_t i = 0; i < plan.stages.size(); ++i) {
    const Stage& stage = plan.stages[i];
    if (stage.kind != StageKind::Grip && stage.kind != StageKind::Release) continue;
    ++gripper_stages;
    const bool close = stage.kind == StageKind::Grip;
    size_t after = 0;  // index in ops of the last move of an earlier stage
    size_t before = program.ops.size();
    for (size_t k = 0; k < program.ops.size(); ++k) {
      const auto it = stage_of.find(&program.ops[k]);
      const bool is_start = &program.ops[k] == moves[0];
      if (is_start || (it != stage_of.end() && it->second < static_cast<int>(i))) after = k;
      if (it != stage_of.end() && it->second > static_cast<int>(i) &&
          before == program.ops.size()) {
        before = k;
      }
    }
    std::vector<std::pair<int, bool>> switched;
    double paused = 0;
    for (size_t k = after + 1; k < before; ++k) {
      const ProgramOp& op = program.ops[k];
      if (op.kind == ProgramOp::Kind::Output) switched.emplace_back(op.output, op.on);
      if (op.kind == ProgramOp::Kind::Wait) paused += op.seconds;
    }
    std::vector<std::pair<int, bool>> want;
    if (close) {
      if (open_output) want.emplace_back(*open_output, false);
      want.emplace_back(close_output, true);
    } else {
      want.emplace_back(close_output, false);
      if (open_output) want.emplace_back(*open_output, true);
    }
    const std::string where = fmt::format("stage {} ({})", i + 1, stage.name);
    // Waits between the same two moves belong to the wait stages there as well.
    double waits = stage.duration();
    for (size_t j = i + 1; j < plan.stages.size() && plan.stages[j].kind == StageKind::Wait; ++j) {
      waits += plan.stages[j].duration();
    }
    for (size_t j = i; j-- > 0 && plan.stages[j].kind == StageKind::Wait;) {
      waits += plan.stages[j].duration();
    }
    EXPECT_EQ(switched, want) << where;
    expectNear(paused, waits, where + ": pauses");
  }
  int outputs = 0;
  for (const ProgramOp& op : program.ops) outputs += op.kind == ProgramOp::Kind::Output;
  EXPECT_EQ(outputs, gripper_stages * (open_output ? 2 : 1)) << "outputs outside gripper stages";
}

constexpr ExportFormat kTextFormats[] = {ExportFormat::Urscript, ExportFormat::Rapid,
                                         ExportFormat::Krl};

int defaultCloseOutput(ExportFormat format) {
  return format == ExportFormat::Krl ? 1 : 0;
}

std::string source(const std::string& relative) {
  return std::string(PICKPLACE_SOURCE_DIR) + "/" + relative;
}

// ------------------------------------------------------------------ the default program

TEST(Export, DefaultProgramReadsBackAsThePlan) {
  const Plan plan = planOf(std::string(defaultTaskYaml()));
  for (const ExportFormat format : kTextFormats) {
    SCOPED_TRACE(std::string(exportFormatName(format)));
    const ExportedProgram exported = exportOk(plan, format);
    EXPECT_FALSE(exported.convention_known);
    expectFaithful(plan, format, readBack(exported, format), defaultCloseOutput(format));
  }
}

TEST(Export, TheGripperSwitchesBetweenApproachAndDepart) {
  const Plan plan = planOf(std::string(defaultTaskYaml()));
  const ReadProgram program =
      test::readUrscript(exportOk(plan, ExportFormat::Urscript).files[0].text);
  // ops: start, above pick, approach pick, [close on, sleep], depart pick, above place,
  // approach place, [close off, sleep], depart place, home.
  std::vector<std::string> sequence;
  for (const ProgramOp& op : program.ops) {
    switch (op.kind) {
      case ProgramOp::Kind::JointMove:
        sequence.push_back("movej");
        break;
      case ProgramOp::Kind::LineMove:
        sequence.push_back("movel");
        break;
      case ProgramOp::Kind::Output:
        sequence.push_back(fmt::format("out{}={}", op.output, op.on));
        break;
      case ProgramOp::Kind::Wait:
        sequence.push_back(fmt::format("sleep {:g}", op.seconds));
        break;
    }
  }
  const std::vector<std::string> want = {"movej",      "movej",     "movel", "out0=true",
                                         "sleep 0.5",  "movel",     "movej", "movel",
                                         "out0=false", "sleep 0.5", "movel", "movej"};
  EXPECT_EQ(sequence, want);
  // The comments name the stages the moves end: the output comes right after 'approach pick'.
  const std::string text = exportOk(plan, ExportFormat::Urscript).files[0].text;
  const auto approach = text.find("approach pick");
  const auto grip = text.find("set_digital_out(0, True)");
  const auto depart = text.find("depart pick");
  ASSERT_NE(grip, std::string::npos);
  EXPECT_LT(approach, grip);
  EXPECT_LT(grip, depart);
}

// ------------------------------------------------------------------ every example

TEST(Export, EveryExampleReadsBackAsItsPlan) {
  for (const auto& entry : std::filesystem::directory_iterator(source("examples"))) {
    if (entry.path().extension() != ".yaml") continue;
    const Plan plan = planFile(entry.path().string());
    for (const ExportFormat format : kTextFormats) {
      SCOPED_TRACE(
          fmt::format("{}: {}", entry.path().filename().string(), exportFormatName(format)));
      expectFaithful(plan, format, readBack(exportOk(plan, format), format),
                     defaultCloseOutput(format));
    }
  }
}

// ------------------------------------------------------------------ conventions

/// ur5: its URScript and ROS conventions are known (robots/ur5.yaml).
std::string ur5Task(const std::string& io = "") {
  return R"(robot: ur5
units: {length: mm, angle: deg}
tool: {xyz: [0, 0, 100], rpy: [0, 0, 0]}
home: [0, -90, 90, -90, -90, 0]
objects:
  - {name: box, size: [40, 40, 40], at: {xyz: [-400, -150, 50]}}
tasks:
  - pick: box
    place: {xyz: [-400, 150, 50]}
    approach: 80
)" + io;
}

TEST(Export, Ur5IsWrittenInTheUrConvention) {
  const Plan plan = planOf(ur5Task());
  const ExportedProgram exported = exportOk(plan, ExportFormat::Urscript);
  EXPECT_TRUE(exported.convention_known);
  EXPECT_TRUE(exported.notes.empty());
  const ReadProgram program = test::readUrscript(exported.files[0].text);
  EXPECT_NE(program.comments.find("joint convention: ur5's own"), std::string::npos);
  EXPECT_EQ(program.comments.find("UNKNOWN"), std::string::npos);
  expectFaithful(plan, ExportFormat::Urscript, program, 0);
  // No ABB or KUKA convention for a UR arm: the model's own, and the header says so.
  for (const ExportFormat format : {ExportFormat::Rapid, ExportFormat::Krl}) {
    const ExportedProgram other = exportOk(plan, format);
    EXPECT_FALSE(other.convention_known);
    ASSERT_EQ(other.notes.size(), 1u);
    EXPECT_NE(other.notes[0].find("no known"), std::string::npos);
    const ReadProgram read = readBack(other, format);
    EXPECT_NE(read.comments.find("joint convention UNKNOWN: robot ur5"), std::string::npos);
    expectFaithful(plan, format, read, defaultCloseOutput(format));
  }
}

/// A robot whose controllers count every joint differently from the model, with a base and a
/// flange of their own, on a robot standing on a plinth (a base frame in the world).
std::string oddRobotYaml() {
  auto text = builtinRobotYaml("seed6r");
  if (!text) throw std::runtime_error(text.error().message);
  std::string yaml = *text;
  const auto at = yaml.find("base: {xyz: [0, 0, 0], rpy: [0, 0, 0]}");
  yaml.replace(at, std::string("base: {xyz: [0, 0, 0], rpy: [0, 0, 0]}").size(),
               "base: {xyz: [100, -50, 20], rpy: [0, 0, 30]}");
  yaml += R"(
controllers:
  urscript: &odd
    joint_zero: [10, -90, 90, 0, 0, 180]
    joint_sign: [-1, 1, 1, -1, 1, -1]
    base: {xyz: [0, 0, 60], rpy: [0, 0, 180]}
    flange: {xyz: [0, 0, 5], rpy: [0, 0, 90]}
    source: a test convention
  rapid: *odd
  krl: *odd
  jointtrajectory:
    joint_zero: [0, 0, 0, 0, 0, 45]
    joint_sign: [1, -1, 1, 1, 1, 1]
    joint_names: [a, b, c, d, e, f]
)";
  return yaml;
}

Plan oddPlan() {
  const std::string dir = ::testing::TempDir();
  const std::string path = dir + "/odd_robot.yaml";
  EXPECT_TRUE(writeFileAtomically(path, oddRobotYaml()));
  std::string task(defaultTaskYaml());
  task.replace(task.find("robot: seed6r"), 13, "robot: odd_robot.yaml");
  task.replace(task.find("tool: {xyz: [0, 0, 0], rpy: [0, 0, 0]}"), 38,
               "tool: {xyz: [5, 0, 30], rpy: [0, 10, 0]}");
  TaskReadOptions options;
  options.base_dir = dir;
  return planOf(task, options);
}

TEST(Export, AControllerConventionMapsJointsBaseAndFlange) {
  const Plan plan = oddPlan();
  const auto& c = plan.task.robot.spec().controllers.at("urscript");
  EXPECT_NEAR(c.zero[1], -kPi / 2, 1e-15);
  EXPECT_EQ(c.sign[3], -1);
  for (const ExportFormat format : kTextFormats) {
    SCOPED_TRACE(std::string(exportFormatName(format)));
    const ExportedProgram exported = exportOk(plan, format);
    EXPECT_TRUE(exported.convention_known);
    expectFaithful(plan, format, readBack(exported, format), defaultCloseOutput(format));
  }
}

TEST(Export, ConventionsAreCheckedInTheRobotFile) {
  const auto error = [](const std::string& section) {
    auto text = builtinRobotYaml("seed6r");
    auto model = parseRobotYaml(*text + section, "r.yaml");
    EXPECT_FALSE(model) << section;
    return model ? std::string() : model.error().message;
  };
  EXPECT_NE(error("controllers: {urscrpt: {}}\n").find("'urscrpt' is not an export format"),
            std::string::npos);
  EXPECT_NE(error("controllers: {urscrpt: {}}\n").find("did you mean 'urscript'"),
            std::string::npos);
  EXPECT_NE(error("controllers: {krl: {joint_sign: [1, 1, 2, 1, 1, 1]}}\n")
                .find("controllers.krl.joint_sign[2]: a joint sign is 1 or -1"),
            std::string::npos);
  EXPECT_NE(error("controllers: {krl: {joint_zero: [1, 2]}}\n").find("expected 6 numbers"),
            std::string::npos);
  EXPECT_NE(error("controllers: {rapid: {zero: [0, 0, 0, 0, 0, 0]}}\n").find("unknown key 'zero'"),
            std::string::npos);
  EXPECT_NE(error("controllers: {jointtrajectory: {joint_names: [a, b, c, d, e, a]}}\n")
                .find("'a' is named twice"),
            std::string::npos);
  // The line of the field is given.
  EXPECT_NE(error("controllers:\n  krl: {joint_sign: [1, 1, 0, 1, 1, 1]}\n").find(":"),
            std::string::npos);
}

// ------------------------------------------------------------------ the task file's io

TEST(Export, IoOutputsComeFromTheTaskFile) {
  const Plan single = planOf(ur5Task("io: {gripper_close: 3}\n"));
  expectFaithful(single, ExportFormat::Urscript,
                 test::readUrscript(exportOk(single, ExportFormat::Urscript).files[0].text), 3);
  const Plan pair = planOf(ur5Task("io: {gripper_close: 4, gripper_open: 5}\n"));
  for (const ExportFormat format : kTextFormats) {
    SCOPED_TRACE(std::string(exportFormatName(format)));
    expectFaithful(pair, format, readBack(exportOk(pair, format), format), 4, 5);
  }
}

TEST(Export, AnOutputTheControllerDoesNotHaveIsRefused) {
  const Plan zero = planOf(ur5Task("io: {gripper_close: 0}\n"));
  auto krl = exportProgram(zero, ExportFormat::Krl);
  ASSERT_FALSE(krl);
  EXPECT_EQ(krl.error().kind, ErrorKind::BadInput);
  EXPECT_NE(krl.error().message.find("io.gripper_close: KRL's $OUT takes outputs 1 to 4096, got 0"),
            std::string::npos)
      << krl.error().message;
  const Plan nine = planOf(ur5Task("io: {gripper_close: 1, gripper_open: 9}\n"));
  auto ur = exportProgram(nine, ExportFormat::Urscript);
  ASSERT_FALSE(ur);
  EXPECT_NE(ur.error().message.find("io.gripper_open: URScript's set_digital_out takes outputs 0 "
                                    "to 7, got 9"),
            std::string::npos)
      << ur.error().message;
}

TEST(Export, TheIoSectionIsValidated) {
  const auto error = [](const std::string& io) {
    auto task = parseTaskYaml(std::string(defaultTaskYaml()) + io, "t.yaml");
    EXPECT_FALSE(task) << io;
    return task ? std::string() : task.error().message;
  };
  EXPECT_NE(error("io: {gripper_clse: 1}\n").find("did you mean 'gripper_close'"),
            std::string::npos);
  EXPECT_NE(error("io: {gripper_close: -1}\n")
                .find("io.gripper_close: expected a digital output number from 0 to 4096, got -1"),
            std::string::npos);
  EXPECT_NE(error("io: {gripper_close: 1.5}\n").find("io.gripper_close"), std::string::npos);
  EXPECT_NE(error("io: {gripper_close: 2, gripper_open: 2}\n").find("needs two outputs"),
            std::string::npos);
  EXPECT_NE(error("io: {gripper_open: 2}\n").find("needs io.gripper_close as well"),
            std::string::npos);
  EXPECT_NE(error("io: [1]\n").find("io: expected a mapping"), std::string::npos);
  // A file position: line and column of the value.
  EXPECT_NE(error("io:\n  gripper_close: x\n").find("t.yaml:"), std::string::npos);
  auto ok = parseTaskYaml(std::string(defaultTaskYaml()) + "io: {gripper_close: 2}\n", "t.yaml");
  ASSERT_TRUE(ok) << ok.error().message;
  EXPECT_EQ(ok->io.gripper_close, 2);
  EXPECT_FALSE(ok->io.gripper_open);
}

// ------------------------------------------------------------------ names, headers, zones

TEST(Export, ProgramNames) {
  const Plan plan = planOf(std::string(defaultTaskYaml()));
  auto krl = exportProgram(plan, ExportFormat::Krl, {.program_name = "my-prog"});
  ASSERT_FALSE(krl);
  EXPECT_NE(krl.error().message.find("'my-prog' cannot name a KRL program"), std::string::npos);
  const ExportedProgram ok = exportOk(plan, ExportFormat::Krl, "cell_1");
  EXPECT_NE(ok.files[0].text.find("DEF cell_1( )"), std::string::npos);
  EXPECT_NE(ok.files[1].text.find("DEFDAT cell_1"), std::string::npos);
  EXPECT_TRUE(exportOk(plan, ExportFormat::Urscript, "my-prog")
                  .files[0]
                  .text.starts_with("def my_prog():"));
  EXPECT_TRUE(exportOk(plan, ExportFormat::Rapid, "1st cell")
                  .files[0]
                  .text.starts_with("MODULE m1st_cell\n"));
}

TEST(Export, TheHeaderSaysWhenTheConventionIsUnknown) {
  const Plan plan = planOf(std::string(defaultTaskYaml()));
  for (const ExportFormat format : kTextFormats) {
    const ExportedProgram exported = exportOk(plan, format);
    ASSERT_EQ(exported.notes.size(), 1u);
    EXPECT_NE(exported.notes[0].find("robot seed6r has no known"), std::string::npos);
    const ReadProgram program = readBack(exported, format);
    EXPECT_NE(program.comments.find("joint convention UNKNOWN: robot seed6r"), std::string::npos)
        << exportFormatName(format);
    EXPECT_NE(program.comments.find("fine point"), std::string::npos);
  }
}

/// The plan's zones as every controller writes them: the blended moves (and only those) end
/// with the zone radius.
TEST(Export, ThePlansZonesAreExported) {
  const Plan plan = planFile(source("examples/pick_place_zones.yaml"));
  const Plan stopped = planFile(source("examples/pick_place.yaml"));
  int blended = 0;
  for (const Stage& stage : plan.stages) blended += stage.blend ? 1 : 0;
  ASSERT_EQ(blended, 4) << "above pick, depart pick, above place, depart place";
  for (const ExportFormat format : kTextFormats) {
    SCOPED_TRACE(std::string(exportFormatName(format)));
    const ReadProgram read = readBack(exportOk(plan, format), format);
    // The targets are the corners the controller rounds, not points on the plan's rounded path.
    const ReadProgram fine = readBack(exportOk(stopped, format), format);
    ASSERT_EQ(read.moves().size(), fine.moves().size());
    for (std::size_t k = 0; k < read.moves().size(); ++k) {
      const ProgramOp& a = *read.moves()[k];
      const ProgramOp& b = *fine.moves()[k];
      ASSERT_EQ(a.kind, b.kind) << "move " << k;
      if (a.kind == ProgramOp::Kind::JointMove) {
        EXPECT_LE((a.q - b.q).cwiseAbs().maxCoeff(), 1e-6) << "move " << k;
      } else {
        EXPECT_LE((a.X.translation() - b.X.translation()).norm(), 1e-6) << "move " << k;
      }
    }
    int zoned = 0;
    for (const ProgramOp* op : read.moves()) {
      const auto& p = op->params;
      const double r = format == ExportFormat::Urscript ? p.at("r")
                       : format == ExportFormat::Rapid  ? p.at("zone")
                       : p.at("approximated") > 0       ? p.at("cdis")
                                                        : 0.0;
      if (r > 0) {
        EXPECT_NEAR(r, 0.010, 1e-9);
        ++zoned;
      }
    }
    EXPECT_EQ(zoned, blended);
  }
}

/// The writers take any move's zone radius.
TEST(Export, AZoneRadiusReachesEveryWriter) {
  const Plan plan = planOf(std::string(defaultTaskYaml()));
  for (const ExportFormat format : kTextFormats) {
    SCOPED_TRACE(std::string(exportFormatName(format)));
    exporting::ControllerProgram program = exporting::buildControllerProgram(plan, format);
    for (auto& ins : program.instructions) ins.zone_radius = 0.005;
    const ExportOptions options;
    auto exported = format == ExportFormat::Urscript ? exporting::writeUrscript(program, options)
                    : format == ExportFormat::Rapid  ? exporting::writeRapid(program, options)
                                                     : exporting::writeKrl(program, options);
    ASSERT_TRUE(exported) << exported.error().message;
    const ReadProgram read = readBack(*exported, format);
    for (const ProgramOp* op : read.moves()) {
      switch (format) {
        case ExportFormat::Urscript:
          EXPECT_NEAR(op->params.at("r"), 0.005, 1e-12);
          break;
        case ExportFormat::Rapid:
          EXPECT_NEAR(op->params.at("zone"), 0.005, 1e-12);
          break;
        default:
          EXPECT_EQ(op->params.at("approximated"), 1);
          EXPECT_NEAR(op->params.at("cdis"), 0.005, 1e-12);
      }
    }
  }
}

// ------------------------------------------------------------------ JointTrajectory

void expectTrajectoryOfPlan(const Plan& plan) {
  const ExportedProgram exported = exportOk(plan, ExportFormat::JointTrajectory);
  ASSERT_EQ(exported.files.size(), 1u);
  const nlohmann::json j = nlohmann::json::parse(exported.files[0].text);
  const Expected expected = expectedFor(plan, ExportFormat::JointTrajectory);
  std::vector<std::string> names = expected.c.joint_names;
  if (names.empty()) {
    for (int i = 0; i < kDof; ++i) names.push_back(plan.task.robot.joint(i).name);
  }
  EXPECT_EQ(j["joint_names"].get<std::vector<std::string>>(), names);
  EXPECT_EQ(j["header"]["frame_id"], "");
  const auto& points = j["points"];
  const PlanSamples samples(plan);
  ASSERT_EQ(points.size(), samples.size());
  long long previous_ns = -1;
  for (size_t k = 0; k < points.size(); ++k) {
    const auto& p = points[k];
    const TrajectorySample& s = samples[k];
    const auto vec = [&](const char* key) {
      const auto v = p[key].get<std::vector<double>>();
      EXPECT_EQ(v.size(), 6u);
      JointVector out;
      for (int i = 0; i < kDof; ++i) out[i] = v[static_cast<size_t>(i)];
      return out;
    };
    const JointVector signs = expected.joints(JointVector::Ones()) - expected.c.zero;
    EXPECT_LE((vec("positions") - expected.joints(s.q)).cwiseAbs().maxCoeff(), 1e-12) << k;
    EXPECT_LE((vec("velocities") - signs.cwiseProduct(s.qd)).cwiseAbs().maxCoeff(), 1e-12) << k;
    EXPECT_LE((vec("accelerations") - signs.cwiseProduct(s.qdd)).cwiseAbs().maxCoeff(), 1e-12);
    const long long sec = p["time_from_start"]["sec"];
    const long long nanosec = p["time_from_start"]["nanosec"];
    ASSERT_GE(nanosec, 0);
    ASSERT_LT(nanosec, 1000000000LL);
    const long long ns = sec * 1000000000LL + nanosec;
    EXPECT_LE(std::abs(static_cast<double>(ns) * 1e-9 - s.t), 0.5e-9 + 1e-15 * s.t) << k;
    EXPECT_GT(ns, previous_ns) << "time_from_start increases at point " << k;
    previous_ns = ns;
  }
  EXPECT_LE(std::abs(static_cast<double>(previous_ns) * 1e-9 - plan.report.cycle_time_s), 0.5e-9)
      << "the last point at the cycle time";
}

TEST(Export, JointTrajectoryHoldsEverySample) {
  expectTrajectoryOfPlan(planOf(std::string(defaultTaskYaml())));
  expectTrajectoryOfPlan(planOf(ur5Task()));
  expectTrajectoryOfPlan(oddPlan());
}

TEST(Export, JointTrajectoryAtAnotherSampleTime) {
  auto task = parseTaskYaml(std::string(defaultTaskYaml()), "t.yaml");
  ASSERT_TRUE(task);
  PlanOptions options;
  options.dt = 0.01;
  auto plan = planProgram(*task, options);
  ASSERT_TRUE(plan);
  EXPECT_LT(plan->sample_times.size(), 1200u);
  expectTrajectoryOfPlan(*plan);
}

TEST(Export, FormatNames) {
  for (const auto name : kExportFormatNames) {
    const auto format = parseExportFormat(name);
    ASSERT_TRUE(format) << name;
    EXPECT_EQ(exportFormatName(*format), name);
  }
  EXPECT_FALSE(parseExportFormat("gcode"));
}

}  // namespace
}  // namespace pickplace
