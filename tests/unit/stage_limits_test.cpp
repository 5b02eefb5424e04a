// Which limit binds where (program/stage_limits.hpp): the spans of the report's cycle against
// its profiles (an LSPB PTP at speed 0.5 is bound by its leading joint's acceleration, then its
// velocity, then its acceleration; a line at 100 mm/s by the TCP speed over its cruise), every
// span against the samples it covers, and a line re-timed by the joints (TOPP) bound by them.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "pickplace/formats/plan_json.hpp"
#include "pickplace/formats/task_file.hpp"
#include "pickplace/program/planner.hpp"
#include "plan_helpers.hpp"

namespace pickplace {
namespace {

using test::planOk;

/// The default program (the report's cycle: lspb PTPs at speed 0.5, 50 mm lines at 100 mm/s and
/// 1 m/s^2) with its lines at `speed` [m/s] and `acceleration` [m/s^2].
TaskFile cycle(double speed, double acceleration) {
  auto task = defaultTask();
  if (!task) throw std::runtime_error(task.error().message);
  for (PickPlaceTask& t : task->tasks) {
    t.linear.speed = speed;
    t.linear.acceleration = acceleration;
  }
  return std::move(task).value();
}

double spanTime(const Stage& stage, const std::string& limit) {
  double sum = 0;
  for (const StageLimitSpan& span : stage.limited_by) {
    if (span.limit == limit) sum += span.to_s - span.from_s;
  }
  return sum;
}

/// Every span lies in its stage, in time order, and every sample it covers has the limit it
/// names within 0.5 % (of the PTP's scaled limits, the line's TCP speed).
void expectSpansHold(const Plan& plan) {
  const RobotModel& model = plan.task.robot;
  for (size_t i = 0; i < plan.stages.size(); ++i) {
    const Stage& stage = plan.stages[i];
    const Step& step = plan.steps[i];
    const bool moves = stage.kind == StageKind::Ptp || stage.kind == StageKind::Lin;
    if (!moves) {
      EXPECT_TRUE(stage.limited_by.empty()) << stage.name;
    }
    double last = -1;
    for (const StageLimitSpan& span : stage.limited_by) {
      EXPECT_GE(span.from_s, stage.start_s - 1e-9) << stage.name;
      EXPECT_LE(span.to_s, stage.end_s + 1e-9) << stage.name;
      EXPECT_LE(span.from_s, span.to_s);
      EXPECT_GT(span.from_s, last) << stage.name << ": spans overlap";
      last = span.to_s;
      const double scale = stage.kind == StageKind::Ptp ? step.joint.speed : 1.0;
      for (const TrajectorySample& s : PlanSamples(plan).all()) {
        if (s.t < span.from_s - 1e-12 || s.t > span.to_s + 1e-12) continue;
        if (span.limit == "TCP speed") continue;  // a finite difference, checked by duration
        bool held = false;
        for (int j = 0; j < kDof; ++j) {
          const JointLimits& l = model.limits(j);
          const std::string name = model.joint(j).name;
          if (span.limit == name + " velocity")
            held = std::abs(s.qd[j]) >= 0.995 * l.max_velocity * scale;
          if (span.limit == name + " acceleration")
            held = std::abs(s.qdd[j]) >= 0.995 * l.max_acceleration * scale * scale;
        }
        ASSERT_TRUE(held) << stage.name << ": " << span.limit << " at t = " << s.t;
      }
    }
  }
}

TEST(StageLimits, TheReportCycleIsBoundByItsProfiles) {
  const Plan plan = planOk(cycle(0.1, 1.0));
  expectSpansHold(plan);
  const RobotModel& model = plan.task.robot;
  for (const Stage& stage : plan.stages) {
    if (stage.kind == StageKind::Ptp) {
      // Accelerate, cruise, brake: one joint's acceleration, velocity, acceleration.
      ASSERT_EQ(stage.limited_by.size(), 3u) << stage.name;
      const std::string& a = stage.limited_by[0].limit;
      const std::string& v = stage.limited_by[1].limit;
      EXPECT_EQ(stage.limited_by[2].limit, a);
      ASSERT_EQ(a.substr(0, a.find(' ')), v.substr(0, v.find(' '))) << stage.name;
      EXPECT_EQ(v.substr(v.find(' ')), " velocity");
      int joint = -1;
      for (int j = 0; j < kDof; ++j)
        if (model.joint(j).name == v.substr(0, v.find(' '))) joint = j;
      ASSERT_GE(joint, 0);
      // The trapezoid's ramp takes v s / (a s^2) = v / (a s), sampled at 1 ms.
      const JointLimits& l = model.limits(joint);
      const double ramp = l.max_velocity / (l.max_acceleration * 0.5);
      EXPECT_NEAR(stage.limited_by[0].to_s - stage.limited_by[0].from_s, ramp, 2.5e-3);
      EXPECT_NEAR(spanTime(stage, v), stage.duration() - 2 * ramp, 2.5e-3) << stage.name;
    } else if (stage.kind == StageKind::Lin) {
      // 50 mm at 100 mm/s, ramps of 0.1 s at 1 m/s^2: 0.4 s of cruise at the TCP speed.
      ASSERT_EQ(stage.limited_by.size(), 1u) << stage.name;
      EXPECT_EQ(stage.limited_by[0].limit, "TCP speed");
      EXPECT_NEAR(spanTime(stage, "TCP speed"), 0.4, 2.5e-3) << stage.name;
    }
  }
  // plan --json: every move has its list, the gripper stages none.
  const auto json = planToJson(plan, false);
  for (const auto& stage : json["stages"]) {
    const bool moves = stage["kind"] == "ptp" || stage["kind"] == "lin";
    ASSERT_EQ(stage.contains("limited_by"), moves) << stage["name"];
    if (!moves) continue;
    ASSERT_FALSE(stage["limited_by"].empty());
    for (const auto& span : stage["limited_by"]) {
      EXPECT_TRUE(span.contains("limit") && span.contains("from_s") && span.contains("to_s"));
    }
  }
}

TEST(StageLimits, AFastLineIsBoundByTheJoints) {
  // 2 m/s and 20 m/s^2 on 50 mm: the joints set the line's time (re-timed by TOPP-RA), their
  // accelerations binding nearly all the way.
  const Plan plan = planOk(cycle(2.0, 20.0));
  expectSpansHold(plan);
  for (const Stage& stage : plan.stages) {
    if (stage.kind != StageKind::Lin) continue;
    double joints = 0;
    for (const StageLimitSpan& span : stage.limited_by) {
      EXPECT_NE(span.limit, "TCP speed") << stage.name;
      joints += span.to_s - span.from_s;
    }
    EXPECT_GT(joints, 0.95 * stage.duration()) << stage.name;
  }
}

}  // namespace
}  // namespace pickplace
