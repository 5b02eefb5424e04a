// The planner's routing of joint moves (docs/routing.md) in a cell whose straight PTP swings
// the arm through a post: routed around it, free at every sample (and between: at a tenth of
// the sample time) by FCL through the collision module, the same plan run to run, the plain
// PTP kept where it is clean and with avoid_collisions off, lines never bent, and the
// impossible cells failing with the obstacle named.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "pickplace/collision/arm_collision.hpp"
#include "pickplace/formats/atomic_file.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "plan_helpers.hpp"

namespace pickplace {
namespace {

/// The report's example with a post (an object never picked) on the arc from pick to place
/// (tests/data/cells/post_object_move.yaml): the straight joint move above the place runs the
/// held cube's gripper through it. `post_at`: the post's xyz instead, mm; `extra`: lines added.
std::string postCell(const std::string& extra = "", const std::string& post_at = "") {
  auto text =
      readTextFile(std::string(PICKPLACE_SOURCE_DIR) + "/tests/data/cells/post_object_move.yaml");
  if (!text) throw std::runtime_error(text.error().message);
  if (!post_at.empty()) {
    const std::string at = "size: [30, 30, 80], at: {xyz: [120, 120, 80]";
    const size_t where = text->find(at);
    if (where == std::string::npos) throw std::runtime_error("no post in the fixture");
    text->replace(where, at.size(), "size: [30, 30, 80], at: {xyz: " + post_at);
  }
  return *text + extra;
}

int postIndex(const TaskFile& task) {
  for (size_t i = 0; i < task.objects.size(); ++i) {
    if (task.objects[i].name == "post") return static_cast<int>(i);
  }
  return -1;
}

/// The deepest the arm gets into the post over the plan, sampled every `dt` s (FCL: the
/// collision module's checker with the post alone).
double deepestIntoPost(const Plan& plan, double dt) {
  const TaskFile& task = plan.task;
  const ArmCollisionChecker post(task.robot, std::nullopt,
                                 {task.objects[static_cast<size_t>(postIndex(task))]},
                                 {.table_tolerance = 1e-6, .object_tolerance = 0});
  double deepest = -std::numeric_limits<double>::infinity();
  for (double t = 0; t <= plan.trajectory.duration(); t += dt) {
    const ArmCheckResult r = post.check(linkFrames(task.robot, plan.trajectory.at(t).joints.q));
    deepest = std::max(deepest, r.hits.empty() ? -r.clearance : r.hits.front().penetration);
  }
  return deepest;
}

const Stage* stageNamed(const Plan& plan, const std::string& name) {
  for (const Stage& s : plan.stages) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

TEST(PtpRouting, TheStraightMoveThroughThePostCollides) {
  const TaskFile task = test::parse(postCell("planning: {avoid_collisions: false}\n"));
  PlanOptions unchecked;
  unchecked.check_collisions = false;
  auto plan = planProgram(task, unchecked);
  ASSERT_TRUE(plan) << plan.error().message;
  EXPECT_GT(deepestIntoPost(*plan, plan->dt), 0.005);  // the cell is what the next tests need
  for (const Stage& s : plan->stages) EXPECT_TRUE(s.routed_around.empty()) << s.name;
  // Not routed, the planner's collision pass fails it naming the post.
  auto checked = planProgram(task);
  ASSERT_FALSE(checked);
  EXPECT_EQ(checked.error().kind, ErrorKind::Collision);
  EXPECT_NE(checked.error().message.find("'post'"), std::string::npos) << checked.error().message;
}

TEST(PtpRouting, AnObstacleOfTheTaskFileIsRoutedAroundAndThePlanPassesTheCollisionPass) {
  // The post as a fixed obstacle of the task file (a box standing on the table).
  std::string text = postCell();
  text.replace(text.find("  - {name: post"), text.find("tasks:") - text.find("  - {name: post"),
               "");
  text.insert(text.find("tasks:"),
              "obstacles:\n  - {name: post, box: [30, 30, 100], at: {xyz: [120, 120, -20]}}\n");
  const Plan plan = test::planOk(test::parse(text));  // the collision pass checks it all
  const Stage* above_place = stageNamed(plan, "above place");
  ASSERT_NE(above_place, nullptr);
  EXPECT_EQ(above_place->routed_around, std::vector<std::string>{"post"});
  EXPECT_GT(plan.report.clearance.distance_m, 0);
  for (const Stage& s : plan.stages) {
    if (&s != above_place) {
      EXPECT_TRUE(s.routed_around.empty()) << s.name;
    }
  }
}

TEST(PtpRouting, AColidingMoveIsRoutedAroundThePostFreeAtEverySampleAndBetween) {
  const Plan plan = test::planOk(test::parse(postCell()));
  const Stage* above_place = stageNamed(plan, "above place");
  ASSERT_NE(above_place, nullptr);
  EXPECT_EQ(above_place->routed_around, std::vector<std::string>{"post"});
  EXPECT_GE(above_place->routed_waypoints, 1);
  EXPECT_LT(deepestIntoPost(plan, plan.dt), 0);
  EXPECT_LT(deepestIntoPost(plan, plan.dt / 10), 0);
  // The clean moves stay plain PTPs; the lines are never routed.
  for (const Stage& s : plan.stages) {
    if (&s != above_place) {
      EXPECT_TRUE(s.routed_around.empty()) << s.name;
    }
  }
  // It still ends where the straight move ends and keeps the joint limits (the planner's own
  // checks passed); the routed stage is timed as one path, so it passes its waypoints without
  // stopping: no sample inside the stage at rest.
  int segments = 0;
  for (const Segment& seg : plan.trajectory.segments()) segments += seg.label == "above place";
  EXPECT_EQ(segments, 1);
  const PlanSamples samples(plan);
  for (int k = above_place->first_sample + 1; k < above_place->last_sample; ++k) {
    EXPECT_GT(samples[static_cast<size_t>(k)].qd.norm(), 1e-6) << k;
  }
}

TEST(PtpRouting, SeededPlansAreIdenticalRunToRun) {
  const TaskFile task = test::parse(postCell("planning: {seed: 7}\n"));
  const Plan a = test::planOk(task), b = test::planOk(task);
  const PlanSamples a_samples(a), b_samples(b);
  ASSERT_EQ(a_samples.size(), b_samples.size());
  for (size_t i = 0; i < a_samples.size(); ++i) {
    ASSERT_EQ(a_samples[i].q, b_samples[i].q) << i;
    ASSERT_EQ(a_samples[i].t, b_samples[i].t) << i;
  }
}

TEST(PtpRouting, AClearanceIsKept) {
  const Plan plan = test::planOk(test::parse(postCell("planning: {clearance: 10}\n")));
  EXPECT_LT(deepestIntoPost(plan, plan.dt / 10), -0.010);
}

TEST(PtpRouting, ACleanCellIsPlannedAsWithoutRouting) {
  // The post out of the way: the plan is the same with and without avoid_collisions.
  const Plan routed = test::planOk(test::parse(postCell("", "[-150, -150, 80]")));
  const Plan plain = test::planOk(
      test::parse(postCell("planning: {avoid_collisions: false}\n", "[-150, -150, 80]")));
  const PlanSamples routed_samples(routed), plain_samples(plain);
  ASSERT_EQ(routed_samples.size(), plain_samples.size());
  for (size_t i = 0; i < routed_samples.size(); ++i) {
    ASSERT_EQ(routed_samples[i].q, plain_samples[i].q) << i;
  }
}

TEST(PtpRouting, AGoalInsideAnObstacleFailsNamingIt) {
  // The post stands where the gripper waits above the place.
  auto plan = planProgram(test::parse(postCell("", "[0, 170, 100]")));
  ASSERT_FALSE(plan);
  EXPECT_EQ(plan.error().kind, ErrorKind::Collision);
  EXPECT_NE(plan.error().message.find("'post'"), std::string::npos) << plan.error().message;
  EXPECT_NE(plan.error().message.find("the goal collides with 'post'"), std::string::npos)
      << plan.error().message;
  EXPECT_EQ(plan.error().location.stage_name, "above place");
}

TEST(PtpRouting, APlaceBoxedInFailsNamingTheBoxWithinTheTimeLimit) {
  // Walls round the place from the table up and a lid: the arm cannot reach in at all.
  const std::string walls =
      R"(  - {name: wall_w, size: [10, 140, 300], at: {xyz: [-60, 170, 300], rpy: [180, 0, 0]}}
  - {name: wall_e, size: [10, 140, 300], at: {xyz: [60, 170, 300], rpy: [180, 0, 0]}}
  - {name: wall_s, size: [130, 10, 300], at: {xyz: [0, 105, 300], rpy: [180, 0, 0]}}
  - {name: wall_n, size: [130, 10, 300], at: {xyz: [0, 235, 300], rpy: [180, 0, 0]}}
  - {name: lid, size: [130, 140, 10], at: {xyz: [0, 170, 310], rpy: [180, 0, 0]}}
)";
  std::string text = postCell("planning: {time_limit: 0.2}\n");
  text.insert(text.find("tasks:"), walls);
  auto plan = planProgram(test::parse(text));
  ASSERT_FALSE(plan);
  EXPECT_EQ(plan.error().kind, ErrorKind::Collision);
  EXPECT_EQ(plan.error().location.stage_name, "above place");
  const std::string& m = plan.error().message;
  EXPECT_NE(m.find("no way around was found: the goal collides with '"), std::string::npos) << m;
  const std::string named = m.substr(m.rfind("collides with '") + 15);
  EXPECT_TRUE(named.starts_with("wall_") || named.starts_with("lid")) << m;
}

}  // namespace
}  // namespace pickplace
