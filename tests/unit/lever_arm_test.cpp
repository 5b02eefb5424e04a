// The lever arms of the router's clearance (ArmQuery::lever_arms, CurveCover): a look covers a
// curve as far as the points can move, never farther. The clearance to a small ball moves no
// faster than the nearest point of the arm, the tool or the held object does, so between two
// configurations it changes by at most what CurveCover allows from the first one's lever arms.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "pickplace/collision/checker.hpp"
#include "pickplace/formats/task_file.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/planning/arm_validity.hpp"
#include "pickplace/program/task.hpp"
#include "test_helpers.hpp"

namespace pickplace {
namespace {

/// seed6r (or another arm) with a gripper of four solids, holding a 40 x 30 x 50 mm box 20 mm
/// beyond the TCP, and a ball of 1 mm whose place each trial sets.
TaskFile cellWithTool(const std::string& robot) {
  const std::string yaml = "robot: " + robot + R"(
units: {length: mm, angle: deg}
tool:
  xyz: [0, 0, 60]
  geometry:
    - {name: body,         box: [40, 60, 30],                 at: {xyz: [0, 0, 0]}}
    - {name: finger_left,  box: [10, 8, 30], at: {xyz: [0, 6, 30]},  open: [0, 12, 0]}
    - {name: finger_right, box: [10, 8, 30], at: {xyz: [0, -6, 30]}, open: [0, -12, 0]}
    - {name: camera,       cylinder: {radius: 10, height: 20}, at: {xyz: [30, 0, 0], rpy: [0, 90, 0]}}
objects:
  - {name: box, size: [40, 30, 50], at: {xyz: [300, 0, 0], rpy: [180, 0, 0]}}
obstacles:
  - {name: ball, sphere: {radius: 1}, at: {xyz: [0, 0, 2000]}}
tasks:
  - pick: box
    place: {xyz: [0, 300, 0], rpy: [180, 0, 0]}
)";
  auto task = parseTaskYaml(yaml, "lever.yaml");
  EXPECT_TRUE(task) << task.error().message;
  return *task;
}

/// Over random configurations, joint rates, steps and ball places: the clearance at q + h rate
/// differs from the one at q by no more than A h + B h^2 / 2 (CurveCover, the lever arms at q),
/// and the lever arms are no larger than motionBound(); for the first joint they are well below
/// it on average (the bound is not the global one in disguise). The table is left out; the arm
/// against itself counts (half its distance, which closes at most twice as fast). Two kinds of
/// trial: one joint turning a little with the ball near the tool (where the points farthest
/// from the axes are, so the bound is nearly reached: a lever arm too short shows), and every
/// joint turning far with the ball anywhere (where the lever arms grow: the B term).
void expectLeverArmsBoundTheMotion(const std::string& robot_name) {
  TaskFile task = cellWithTool(robot_name);
  const RobotModel& robot = task.robot;
  Cell cell = cellOf(task);
  cell.table_z = std::nullopt;
  HeldObject held;
  held.object = 0;
  held.X_TO.translation() = Vector3(0, 0, 0.02);
  std::mt19937_64 rng(1225);
  std::uniform_real_distribution<double> unit(-1, 1), zero_one(0, 1);
  const double reach = robot.chainLength();
  int trials = 0;
  double ratio_sum = 0, closest = 0;  // closest: the largest change over its bound
  const int places = test::caseCount(40000);
  for (int place = 0; place < places; ++place) {
    const bool one_joint = place % 2 == 0;
    JointVector q, rate = JointVector::Zero();
    for (int i = 0; i < kDof; ++i) {
      q[i] = robot.limits(i).min + zero_one(rng) * (robot.limits(i).max - robot.limits(i).min);
      if (!one_joint) rate[i] = unit(rng);
    }
    if (one_joint) rate[static_cast<int>(rng() % kDof)] = unit(rng) > 0 ? 1 : -1;
    // The ball within 5-15 cm of the TCP, or anywhere within the arm's reach.
    const Vector3 near_tool =
        linkFrames(robot, q).tcp().translation() +
        Vector3(unit(rng), unit(rng), unit(rng)).normalized() * (0.05 + 0.1 * zero_one(rng));
    cell.obstacles.back().X_WO.translation() =
        one_joint ? near_tool : Vector3(unit(rng), unit(rng), unit(rng)) * reach;
    const ArmValidity validity(robot, cell, task.tool_geometry, held);
    JointVector lever;
    const double d0 = validity.look(q, std::numeric_limits<double>::infinity(), lever);
    for (int i = 0; i < kDof; ++i) ASSERT_LE(lever[i], validity.motionBound()[i] + 1e-15);
    ratio_sum += lever[0] / validity.motionBound()[0];
    const CurveCover cover(validity, rate);
    for (const double h :
         one_joint ? std::vector<double>{1e-3, 1e-2} : std::vector<double>{0.1, 0.3, 1.0}) {
      const double d1 = validity.clearance(q + h * rate, std::numeric_limits<double>::infinity());
      const double moved = cover.rateAt(lever) * h + cover.growth() * h * h / 2;
      if (d0 <= 0 || d1 <= 0) continue;
      ++trials;
      ASSERT_LE(std::abs(d1 - d0), moved + 1e-12)
          << robot_name << " place " << place << " h " << h << " q " << q.transpose() << " rate "
          << rate.transpose();
      closest = std::max(closest, std::abs(d1 - d0) / moved);
    }
  }
  std::printf(
      "%s: %d trials, the change up to %.3f of its bound, lever 1 / bound 1 %.3f on "
      "average\n",
      robot_name.c_str(), trials, closest, ratio_sum / places);
  EXPECT_GT(trials, places / 2);
  EXPECT_GT(closest, 0.9);  // the bound is nearly reached, so a lever too short would show
  EXPECT_LT(ratio_sum / places, 0.9);
}

/// Along q + tau rate, tau in [0, h], the arm's joint origins, the flange and the held box's
/// centre travel no farther than A h + B h^2 / 2 (their path lengths, summed over 400 steps):
/// over long moves of every joint the lever arms grow (a folded arm unfolding), which the B
/// term bounds. The largest travel over its bound comes close to 1. And a look's span for a
/// margin d (CurveCover::span, the parameter it covers on either side) keeps every point within
/// d on both sides: where the lever arms grow, a span from A alone (d / A) would not.
void expectPointsTravelWithinTheBound(const std::string& robot_name) {
  TaskFile task = cellWithTool(robot_name);
  const RobotModel& robot = task.robot;
  Cell cell = cellOf(task);
  HeldObject held;
  held.object = 0;
  held.X_TO.translation() = Vector3(0, 0, 0.02);
  const ArmValidity validity(robot, cell, task.tool_geometry, held);
  const Vector3 box_centre_in_G(0, 0, 0.025);  // the box spans z in [0, 50 mm] of its grasp frame
  std::mt19937_64 rng(25);
  std::uniform_real_distribution<double> unit(-1, 1), zero_one(0, 1);
  auto points = [&](const JointVector& q) {
    const LinkFrames frames = linkFrames(robot, q);
    std::vector<Vector3> out;
    for (size_t k = 1; k < frames.X_W.size(); ++k) out.push_back(frames.X_W[k].translation());
    out.push_back(frames.tcp() * held.X_TO * box_centre_in_G);
    return out;
  };
  // Each point's path length along q + tau rate, tau in [0, h].
  auto travelAlong = [&](const JointVector& q, const JointVector& rate, double h) {
    constexpr int kSteps = 400;
    std::vector<Vector3> before = points(q);
    std::vector<double> travel(before.size(), 0.0);
    for (int step = 1; step <= kSteps; ++step) {
      const std::vector<Vector3> now = points(q + (h * step / kSteps) * rate);
      for (size_t k = 0; k < now.size(); ++k) travel[k] += (now[k] - before[k]).norm();
      before = now;
    }
    return travel;
  };
  double closest = 0, closest_span = 0;
  for (int trial = 0; trial < test::caseCount(20000); ++trial) {
    JointVector q, rate;
    for (int i = 0; i < kDof; ++i) {
      q[i] = robot.limits(i).min + zero_one(rng) * (robot.limits(i).max - robot.limits(i).min);
      rate[i] = unit(rng);
    }
    // A third of the trials turn the base and the elbow alone, fast: the arm sweeping round
    // while it unfolds or folds, where the lever arm of the first joint grows most.
    if (trial % 3 == 1) rate = JointVector{3 * unit(rng), 0, 3 * unit(rng), 0, 0, 0};
    JointVector lever;
    validity.look(q, std::numeric_limits<double>::infinity(), lever);
    const CurveCover cover(validity, rate);
    for (const double h : {0.1, 0.5, 1.5}) {
      const std::vector<double> travel = travelAlong(q, rate, h);
      const double bound = cover.rateAt(lever) * h + cover.growth() * h * h / 2;
      for (size_t k = 0; k < travel.size(); ++k) {
        ASSERT_LE(travel[k], bound + 1e-12)
            << robot_name << " trial " << trial << " h " << h << " point " << k;
        closest = std::max(closest, travel[k] / bound);
      }
    }
    if (trial % 3 != 1) continue;  // the spans on the base-and-elbow trials
    for (const double margin : {0.05, 0.3, 1.0}) {
      const double h = cover.span(margin, cover.rateAt(lever));
      ASSERT_GE(h, margin / cover.speed() * (1 - 1e-15)) << robot_name << " trial " << trial;
      for (const double side : {1.0, -1.0}) {
        for (const double travel : travelAlong(q, side * rate, h)) {
          ASSERT_LE(travel, margin + 1e-12)
              << robot_name << " trial " << trial << " margin " << margin << " side " << side;
          closest_span = std::max(closest_span, travel / margin);
        }
      }
    }
  }
  std::printf("%s: the travel up to %.3f of its bound, within a span up to %.3f of its margin\n",
              robot_name.c_str(), closest, closest_span);
  EXPECT_GT(closest, 0.7);
  EXPECT_GT(closest_span, 0.7);
}

TEST(LeverArms, BoundHowFarPointsTravelOnSeed6r) {
  expectPointsTravelWithinTheBound("seed6r");
}
TEST(LeverArms, BoundHowFarPointsTravelOnUr5e) {
  expectPointsTravelWithinTheBound("ur5e");
}

/// The router's clearance with a cutoff: an answer below the cutoff is no larger than the one
/// without (a lower bound), and an answer above it means the clearance is above it too, also
/// where the nearest is the arm against itself, whose distance the clearance halves (a pair
/// left out beyond the cutoff may be less than twice it apart).
TEST(ArmValidity, ACutoffNeverHidesAClearanceBelowIt) {
  const double inf = std::numeric_limits<double>::infinity();
  for (const std::string robot_name : {"seed6r", "ur5e"}) {
    TaskFile task = cellWithTool(robot_name);
    const RobotModel& robot = task.robot;
    HeldObject held;
    held.object = 0;
    held.X_TO.translation() = Vector3(0, 0, 0.02);
    const ArmValidity validity(robot, cellOf(task), task.tool_geometry, held);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> zero_one(0, 1);
    int below = 0, self_nearest = 0;
    for (int trial = 0; trial < test::caseCount(20000); ++trial) {
      JointVector q;
      for (int i = 0; i < kDof; ++i) {
        q[i] = robot.limits(i).min + zero_one(rng) * (robot.limits(i).max - robot.limits(i).min);
      }
      const double exact = validity.clearance(q, inf);
      if (!(exact > 0)) continue;
      const ArmCheckResult all = validity.checker().check(q);
      if (all.self_clearance / 2 <= all.clearance) ++self_nearest;
      for (const double fraction : {0.3, 0.6, 0.9, 1.2, 1.8}) {
        const double cutoff = fraction * exact;
        const double answer = validity.clearance(q, cutoff);
        ASSERT_LE(std::min(answer, cutoff), exact + 1e-12)
            << robot_name << " trial " << trial << " cutoff " << cutoff;
        if (cutoff > exact) {
          ++below;
          ASSERT_LE(answer, exact + 1e-12) << robot_name << " trial " << trial;
        }
      }
    }
    EXPECT_GT(below, 100);
    EXPECT_GT(self_nearest, 100);  // the halved self distance is the nearest in many cases
  }
}

TEST(LeverArms, BoundTheMotionOfSeed6r) {
  expectLeverArmsBoundTheMotion("seed6r");
}
TEST(LeverArms, BoundTheMotionOfUr5e) {
  expectLeverArmsBoundTheMotion("ur5e");
}
TEST(LeverArms, BoundTheMotionOfKukaKr6) {
  expectLeverArmsBoundTheMotion("kuka_kr6_r900");
}

}  // namespace
}  // namespace pickplace
