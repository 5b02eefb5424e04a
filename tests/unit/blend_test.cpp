// Zones: `zone:` in task files, blends between every pair of moves (motion/blend.hpp), and the
// blended cycle against the stopped one: every sample within the limits, the path within R of
// each rounded point and the stopped path's own elsewhere, exact at fine points, a shorter cycle.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "pickplace/core/units.hpp"
#include "pickplace/formats/task_file.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/motion/blend.hpp"
#include "plan_helpers.hpp"

namespace pickplace {
namespace {

using test::parse;
using test::planOk;

/// The report's cycle (examples/pick_place.yaml, its motion section last) with `motion_extra`
/// appended to its motion section.
std::string defaultCycle(const std::string& motion_extra = "") {
  return std::string(defaultTaskYaml()) + motion_extra;
}

Vector3 tcpOf(const Plan& plan, const JointVector& q) {
  return forwardKinematics(plan.task.robot, q).translation();
}

/// The invariants of a blended plan against the same program planned with fine points.
void expectBlendedPlan(const Plan& blended, const Plan& stopped) {
  ASSERT_EQ(blended.stages.size(), stopped.stages.size());
  const RobotModel& robot = blended.task.robot;
  const std::vector<TrajectorySample> blended_samples = PlanSamples(blended).all();
  const std::vector<TrajectorySample> stopped_samples = PlanSamples(stopped).all();
  // Every sample within the limits.
  for (const TrajectorySample& s : blended_samples) {
    for (int i = 0; i < kDof; ++i) {
      ASSERT_LE(std::abs(s.qd[i]), robot.limits(i).max_velocity * (1 + 1e-9)) << s.t;
      ASSERT_LE(std::abs(s.qdd[i]), robot.limits(i).max_acceleration * (1 + 1e-9)) << s.t;
      ASSERT_GE(s.q[i], robot.limits(i).min - 1e-9);
      ASSERT_LE(s.q[i], robot.limits(i).max + 1e-9);
    }
  }
  for (size_t k = 0; k < blended.stages.size(); ++k) {
    const Stage& stage = blended.stages[k];
    const Stage& fine = stopped.stages[k];
    const double shift = fine.start_s - stage.start_s;  // how much earlier this stage starts
    EXPECT_NEAR(stage.duration(), fine.duration(), 1e-9) << stage.name << ": its own move";
    if (!stage.blend) continue;
    // The path within R of the rounded point over the blend, leaving it only there.
    const Vector3 corner = tcpOf(blended, stopped_samples[static_cast<size_t>(fine.last_sample)].q);
    EXPECT_NEAR(stage.blend->end_s, stage.end_s, 1e-12);
    EXPECT_NEAR(stage.blend->start_s, blended.stages[k + 1].start_s, 1e-12);
    EXPECT_GT(stage.blend->end_s, stage.blend->start_s) << stage.name;
    double reach = 0;
    for (const TrajectorySample& s : blended_samples) {
      if (s.t < stage.blend->start_s - 1e-12 || s.t > stage.blend->end_s + 1e-12) continue;
      reach = std::max(reach, (tcpOf(blended, s.q) - corner).norm());
    }
    EXPECT_LE(reach, stage.zone_m * (1 + 1e-9)) << stage.name;
    EXPECT_LE(reach, stage.blend->reach_m + 2e-4) << stage.name << ": the reach it reports";
    (void)shift;
  }
  // Outside the blends every sample is the stopped plan's, shifted by the time saved before it.
  for (size_t j = 0; j < blended_samples.size(); ++j) {
    const TrajectorySample& s = blended_samples[j];
    bool in_blend = false;
    for (const Stage& stage : blended.stages) {
      if (stage.blend && s.t > stage.blend->start_s - 1e-12 && s.t < stage.blend->end_s + 1e-12) {
        in_blend = true;
      }
    }
    if (in_blend) continue;
    const auto k = static_cast<size_t>(blended.sample_times.stage(j));
    const double t_stopped = s.t + (stopped.stages[k].start_s - blended.stages[k].start_s);
    const JointState want = stopped.trajectory.at(t_stopped).joints;
    ASSERT_LE((s.q - want.q).cwiseAbs().maxCoeff(), 1e-9) << "t = " << s.t;
    ASSERT_LE((s.qd - want.qd).cwiseAbs().maxCoeff(), 1e-9) << "t = " << s.t;
  }
  // Exact, and at rest, at the fine points: the grip, the release and the end.
  for (size_t k = 0; k < blended.stages.size(); ++k) {
    const Stage& stage = blended.stages[k];
    if (stage.kind != StageKind::Grip && stage.kind != StageKind::Release) continue;
    const TrajectorySample& at_grip = blended_samples[static_cast<size_t>(stage.first_sample)];
    const TrajectorySample& want =
        stopped_samples[static_cast<size_t>(stopped.stages[k].first_sample)];
    EXPECT_LE((at_grip.q - want.q).cwiseAbs().maxCoeff(), 1e-12) << stage.name;
    EXPECT_LE(at_grip.qd.cwiseAbs().maxCoeff(), 1e-12) << stage.name;
  }
  EXPECT_LE((blended_samples.back().q - stopped_samples.back().q).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LE(blended_samples.back().qd.cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(blended.report.cycle_time_s, stopped.report.cycle_time_s);
}

// ------------------------------------------------------------------ reading zone:

TEST(ZoneRead, MotionTaskAndStepZonesInTheFilesLengthUnit) {
  const TaskFile file = parse(defaultCycle("  zone: 10\n"));
  EXPECT_NEAR(file.motion.zone, 0.010, 1e-15);
  EXPECT_NEAR(file.tasks.at(0).zone, 0.010, 1e-15) << "a task takes the motion section's";
  const TaskFile metres = parse("units: {length: m}\n" +
                                defaultCycle("  zone: 0.02\n").substr(defaultCycle().find("home")));
  EXPECT_NEAR(metres.motion.zone, 0.02, 1e-15);
  std::string task = defaultCycle("  zone: 10\n");
  task.replace(task.find("    approach: 50"), 16, "    approach: 50\n    zone: fine");
  EXPECT_EQ(parse(task).tasks.at(0).zone, 0.0) << "a task's own zone wins";
  const TaskFile program = parse(R"(robot: seed6r
motion: {zone: 5}
program:
  - movej: [0, 10, 0, 0, 0, 0]
    zone: 20
  - movel: {xyz: [170, 0, 50]}
    zone: 0
  - movej: [0, 0, 0, 0, 0, 0]
)");
  EXPECT_NEAR(program.program.at(0).zone, 0.020, 1e-15);
  EXPECT_EQ(program.program.at(1).zone, 0.0);
  EXPECT_NEAR(program.program.at(2).zone, 0.005, 1e-15) << "the motion section's default";
}

void expectZoneError(const std::string& text, const std::string& field, int line,
                     const std::string& words) {
  auto file = parseTaskYaml(text, "z.yaml");
  ASSERT_FALSE(file) << text;
  const Error& e = file.error();
  EXPECT_EQ(e.kind, ErrorKind::BadInput);
  EXPECT_EQ(e.location.file, "z.yaml");
  EXPECT_EQ(e.location.field, field) << e.message;
  EXPECT_EQ(e.location.line, line) << e.message;
  EXPECT_GT(e.location.column, 0);
  EXPECT_NE(e.message.find(words), std::string::npos) << e.message;
}

TEST(ZoneRead, BadZonesAreRefusedAtTheirLineAndColumn) {
  expectZoneError("robot: seed6r\nmotion: {zone: -1}\ntasks: []\n", "motion.zone", 2,
                  "a zone radius >= 0");
  expectZoneError("robot: seed6r\nmotion:\n  zone: coarse\n", "motion.zone", 3,
                  "or 'fine', got 'coarse'");
  expectZoneError("robot: seed6r\nmotion:\n  zone: [1, 2]\n", "motion.zone", 3,
                  "a zone radius >= 0");
  expectZoneError("robot: seed6r\nprogram:\n  - movej: [0, 0, 0, 0, 0, 0]\n    zone: -3\n",
                  "program[0].zone", 4, "got -3");
  expectZoneError("robot: seed6r\nprogram:\n  - grip\n  - wait: 1\n    zone: 5\n",
                  "program[1].zone", 5, "zone");
  std::string task = defaultCycle();
  task.replace(task.find("    approach: 50"), 16, "    approach: 50\n    zone: x");
  expectZoneError(task, "tasks[0].zone", 16, "got 'x'");
}

// ------------------------------------------------------------------ the blended cycle

TEST(ZonePlan, TheDefaultCycleStopsAtEveryPoint) {
  const Plan plan = planOk(parse(defaultCycle()));
  for (const Stage& stage : plan.stages) {
    EXPECT_EQ(stage.zone_m, 0) << stage.name;
    EXPECT_FALSE(stage.blend) << stage.name;
  }
  for (size_t k = 1; k < plan.stages.size(); ++k) {
    EXPECT_EQ(plan.stages[k].start_s, plan.stages[k - 1].end_s);
  }
}

TEST(ZonePlan, TenMillimetreZonesRoundEveryIntermediatePoint) {
  const Plan stopped = planOk(parse(defaultCycle()));
  const Plan blended = planOk(parse(defaultCycle("  zone: 10\n")));
  const std::vector<std::string> rounded = {"above pick", "depart pick", "above place",
                                            "depart place"};
  for (const Stage& stage : blended.stages) {
    const bool want = std::find(rounded.begin(), rounded.end(), stage.name) != rounded.end();
    EXPECT_EQ(stage.blend.has_value(), want) << stage.name;
    EXPECT_NEAR(stage.zone_m, want ? 0.010 : 0.0, 1e-15)
        << stage.name << ": fine at grip, release, end";
  }
  // No zone shrunk or refused (the cycle's other warnings, as the stopped plan's, may stay).
  for (const std::string& warning : blended.report.warnings) {
    EXPECT_EQ(warning.find("zone"), std::string::npos) << warning;
  }
  expectBlendedPlan(blended, stopped);
}

TEST(ZonePlan, EveryPairOfMovesBlends) {
  // PTP -> PTP -> LIN -> LIN -> PTP -> LIN, each corner a 15 mm zone.
  const std::string program = R"(robot: seed6r
units: {length: mm, angle: deg}
motion: {zone: 15, joint: {speed: 0.5}}
program:
  - movej: [10, -20, 20, 0, 40, 0]
    name: ptp 1
  - movej: {xyz: [170, 0, 60]}
    name: ptp 2
  - movel: {xyz: [170, 60, 60]}
    name: lin 1
  - movel: {xyz: [120, 100, 40], rpy: [180, 0, 20]}
    name: lin 2
  - movej: {xyz: [0, 170, 50]}
    name: ptp 3
  - movel: {xyz: [0, 170, 0]}
    name: lin 3
)";
  const Plan blended = planOk(parse(program));
  std::string fine = program;
  fine.replace(fine.find("zone: 15"), 8, "zone: 0");
  const Plan stopped = planOk(parse(fine));
  for (size_t k = 0; k + 1 < blended.stages.size(); ++k) {
    EXPECT_TRUE(blended.stages[k].blend) << blended.stages[k].name;
  }
  EXPECT_FALSE(blended.stages.back().blend) << "the last point is fine";
  expectBlendedPlan(blended, stopped);
}

TEST(ZonePlan, ABlendThatWouldBreakALimitStopsTheArmAndSaysWhy) {
  // lin 2 starts with joint 3 near its acceleration limit (the line is slowed for the joints)
  // while lin 1 still brakes it the same way: no overlap keeps the sum within the limit.
  const Plan plan = planOk(parse(R"(robot: seed6r
units: {length: mm, angle: deg}
motion: {zone: 15, joint: {speed: 0.5}}
program:
  - movej: {xyz: [170, 0, 60]}
  - movel: {xyz: [170, 60, 60]}
    name: lin 1
  - movel: {xyz: [120, 60, 30], rpy: [180, 0, 30]}
    name: lin 2
)"));
  const Stage& lin1 = plan.stages.at(1);
  EXPECT_FALSE(lin1.blend);
  EXPECT_EQ(lin1.zone_m, 0) << "a fine point after all";
  EXPECT_EQ(plan.stages.at(2).start_s, lin1.end_s);
  bool said = false;
  for (const std::string& w : plan.report.warnings) {
    said = said || (w.find("stage 'lin 1': the 15.0 mm zone cannot be blended (joint 3 would "
                           "leave its acceleration limit") != std::string::npos &&
                    w.find("the arm stops there") != std::string::npos);
  }
  EXPECT_TRUE(said) << ::testing::PrintToString(plan.report.warnings);
  EXPECT_TRUE(plan.stages.at(0).blend) << "the PTP into the line still blends";
}

TEST(ZonePlan, AZoneLargerThanTheMovesAllowIsShrunkAndSaidSo) {
  const Plan stopped = planOk(parse(defaultCycle()));
  const Plan blended = planOk(parse(defaultCycle("  zone: 200\n")));
  ASSERT_FALSE(blended.report.warnings.empty());
  EXPECT_NE(blended.report.warnings.front().find("200.0 mm zone is shrunk"), std::string::npos)
      << blended.report.warnings.front();
  expectBlendedPlan(blended, stopped);
}

TEST(ZonePlan, AGripOrReleaseAlwaysStops) {
  // A zone on the move into a grip point is not used: the grip needs the point.
  const Plan plan = planOk(parse(R"(robot: seed6r
units: {length: mm, angle: deg}
objects: [{name: cube, size: [20, 20, 20], at: {xyz: [170, 0, 0]}}]
program:
  - movej: {xyz: [170, 0, 50]}
    zone: 10
  - movel: {xyz: [170, 0, 0]}
    zone: 10
  - grip: cube
  - movel: {xyz: [170, 0, 50]}
    zone: 10
  - wait: 0.2
)"));
  EXPECT_TRUE(plan.stages[0].blend);
  EXPECT_EQ(plan.stages[1].zone_m, 0);
  EXPECT_FALSE(plan.stages[1].blend);
  EXPECT_EQ(plan.stages[3].zone_m, 0) << "before a wait";
}

// ------------------------------------------------------------------ the trajectory and the blend

TEST(ZoneTrajectory, OverlapsMustFit) {
  const RobotModel robot = parse(defaultCycle()).robot;
  JointMoveRequest request;
  request.profile = ProfileType::Lspb;
  request.to[0] = 0.5;
  auto a = planJointMove(robot, request);
  request.from = request.to;
  request.to[1] = 0.4;
  auto b = planJointMove(robot, request);
  ASSERT_TRUE(a && b);
  Trajectory trajectory;
  ASSERT_TRUE(trajectory.append(*a, "a"));
  EXPECT_FALSE(trajectory.blendWithPrevious(0.1)) << "nothing before it";
  ASSERT_TRUE(trajectory.append(*b, "b"));
  EXPECT_FALSE(trajectory.blendWithPrevious(b->duration + 0.01));
  EXPECT_FALSE(trajectory.blendWithPrevious(-0.01));
  const double before = trajectory.duration();
  ASSERT_TRUE(trajectory.blendWithPrevious(0.2));
  EXPECT_NEAR(trajectory.duration(), before - 0.2, 1e-12);
  // Over the overlap both moves run: the velocities add.
  const double t = a->duration - 0.1;
  const JointState state = trajectory.at(t).joints;
  EXPECT_NEAR(state.qd[0], a->at(t).qd[0], 1e-12);
  EXPECT_NEAR(state.qd[1], b->at(0.1).qd[1], 1e-12);
  EXPECT_NEAR(state.q[1], b->at(0.1).q[1], 1e-12);
  EXPECT_NEAR(state.q[0], a->at(t).q[0], 1e-12);
}

TEST(ZoneTrajectory, BlendRequestsAreChecked) {
  const RobotModel robot = parse(defaultCycle()).robot;
  Segment a, b;
  a.motion = HoldSegment{};
  b.motion = HoldSegment{};
  EXPECT_FALSE(planBlend(robot, a, b, BlendRequest{.radius = 0}));
  EXPECT_FALSE(planBlend(robot, a, b, BlendRequest{.radius = 0.01, .sample_period = 0}));
  EXPECT_FALSE(planBlend(robot, a, b, BlendRequest{.radius = 0.01, .velocity_fraction = 1.5}));
}

}  // namespace
}  // namespace pickplace
