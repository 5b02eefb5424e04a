// The arm's collision model (sim/arm_collision.hpp) and the simulator's link checks: the model's
// pieces, a link against the table at, just above and just below contact, a link through a
// box, the flange end and the gripped object, the default program and every example clean, a
// pose folded into the table failing the run with the link named, and the robot file's
// link_radius.
#include "pickplace/collision/arm_collision.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <random>
#include <string>

#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/formats/robot_file.hpp"
#include "pickplace/formats/task_file.hpp"
#include "pickplace/kinematics/ik.hpp"
#include "pickplace/program/planner.hpp"
#include "pickplace/sim/simulator.hpp"

namespace pickplace {
namespace {

RobotModel robot(const std::string& name) {
  auto model = loadRobot(name);
  if (!model) throw std::runtime_error(model.error().message);
  return std::move(model).value();
}

JointVector deg(double q1, double q2, double q3, double q4, double q5, double q6) {
  JointVector q;
  q << q1, q2, q3, q4, q5, q6;
  return q * kDegToRad;
}

ObjectSpec box(const std::string& name, const Vector3& size, const Pose& X_WG) {
  ObjectSpec object;
  object.name = name;
  object.size = size;
  object.X_WG = X_WG;
  return object;
}

/// A grasp frame at p, z down (the box hangs below p).
Pose topAt(const Vector3& p) {
  Pose X = Pose::Identity();
  X.linear() = rotationFromRpy({kPi, 0, 0});
  X.translation() = p;
  return X;
}

bool hasHit(const ArmCheckResult& result, int link, int object) {
  for (const ArmHit& hit : result.hits) {
    if (hit.link == link && hit.object == object) return true;
  }
  return false;
}

TEST(ArmCollision, Seed6rModelFollowsTheChainTheStudioDraws) {
  const RobotModel seed = robot("seed6r");
  const ArmCollisionModel model(seed);
  // reach = 60 + 150 + 70 + 130 + 90 mm, radius 3 % of it (web/src/scene.js).
  EXPECT_NEAR(ArmCollisionModel::defaultLinkRadius(seed), 0.015, 1e-15);
  const auto& pieces = model.pieces();
  ASSERT_EQ(pieces.size(), 5u);
  // Base column d1, upper arm a2, elbow offset a3, forearm d4, wrist to flange d6.
  const int links[] = {0, 2, 3, 3, 5};
  const double lengths[] = {0.060, 0.150, 0.070, 0.130, 0.090};
  for (size_t k = 0; k < pieces.size(); ++k) {
    EXPECT_EQ(pieces[k].link, links[k]) << k;
    EXPECT_NEAR(pieces[k].length, lengths[k], 1e-12) << k;
    EXPECT_EQ(pieces[k].radius, 0.015) << k;
  }
  EXPECT_TRUE(pieces.front().base_mount);
  EXPECT_EQ(pieces.front().shape, ArmPiece::Shape::Cylinder);
  EXPECT_TRUE(pieces.back().flange_end);
  EXPECT_EQ(pieces.back().shape, ArmPiece::Shape::Cylinder);
  EXPECT_EQ(pieces[1].shape, ArmPiece::Shape::Capsule);
  EXPECT_EQ(model.linkLabel(3), "link 3 (j3)");
  EXPECT_EQ(model.linkLabel(0), "link 0 (base)");
  // The pieces' ends are the frames' points, and their lengths stay put as the arm moves.
  const JointVector q = deg(20, -35, 50, 10, -60, 30);
  const LinkFrames frames = linkFrames(seed, q);
  ArmCollisionModel::Points p;
  model.points(frames, p);
  for (const ArmPiece& piece : pieces) {
    EXPECT_NEAR((p[static_cast<size_t>(piece.to)] - p[static_cast<size_t>(piece.from)]).norm(),
                piece.length, 1e-12);
  }
  EXPECT_NEAR((p[ArmCollisionModel::kPoints - 1] - frames.tcp().translation()).norm(), 0, 1e-15);
}

TEST(ArmCollision, ToolPieceAndStandardDh) {
  const RobotModel seed = robot("seed6r");
  auto tooled = seed.withFrames(Pose::Identity(), Pose(Eigen::Translation3d(0, 0, 0.04)));
  ASSERT_TRUE(tooled);
  const ArmCollisionModel model(*tooled);
  const auto& pieces = model.pieces();
  ASSERT_EQ(pieces.size(), 6u);
  EXPECT_EQ(pieces.back().link, 6);
  EXPECT_NEAR(pieces.back().radius, 0.6 * 0.015, 1e-15);  // the studio's tool radius
  EXPECT_TRUE(pieces[4].flange_end);                      // the piece into the flange too
  EXPECT_EQ(pieces[4].shape, ArmPiece::Shape::Capsule);
  // Standard DH: row k belongs to link k (puma560: the shoulder column is link 1).
  const ArmCollisionModel puma(robot("puma560"));
  EXPECT_EQ(puma.pieces().front().link, 1);
  EXPECT_TRUE(puma.pieces().front().base_mount);
  EXPECT_EQ(puma.pieces()[1].link, 2);
}

// seed6r at (0, 120, -90, 0, 0, 0) deg: the elbow (the end of the upper arm, link 2, and the
// start of the elbow offset, link 3) at z = 60 - 150 / 2 = -15 mm, the lowest point of the arm
// 15 mm (the radius) below it, at -30 mm.
constexpr double kElbowBottom = -0.030;
const JointVector kElbowDown = deg(0, 120, -90, 0, 0, 0);

TEST(ArmCollision, LinkAgainstTheTableAtContact) {
  const RobotModel seed = robot("seed6r");
  const LinkFrames frames = linkFrames(seed, kElbowDown);
  const ArmCollisionChecker checker(seed, kElbowBottom, {});
  const ArmCheckResult result = checker.check(frames);
  EXPECT_TRUE(result.hits.empty());
  EXPECT_NEAR(result.clearance, 0, 1e-9);
  EXPECT_TRUE(result.clearance_link == 2 || result.clearance_link == 3) << result.clearance_link;
  EXPECT_EQ(result.clearance_object, -1);
}

TEST(ArmCollision, LinkJustAboveTheTable) {
  const RobotModel seed = robot("seed6r");
  const LinkFrames frames = linkFrames(seed, kElbowDown);
  const ArmCollisionChecker checker(seed, kElbowBottom - 1e-5, {});
  const ArmCheckResult result = checker.check(frames);
  EXPECT_TRUE(result.hits.empty());
  EXPECT_NEAR(result.clearance, 1e-5, 1e-8);
}

TEST(ArmCollision, LinkJustBelowTheTable) {
  const RobotModel seed = robot("seed6r");
  const LinkFrames frames = linkFrames(seed, kElbowDown);
  const ArmCollisionChecker checker(seed, kElbowBottom + 1e-5, {});
  const ArmCheckResult result = checker.check(frames);
  ASSERT_EQ(result.hits.size(), 2u);
  EXPECT_TRUE(hasHit(result, 2, -1));
  EXPECT_TRUE(hasHit(result, 3, -1));
  for (const ArmHit& hit : result.hits) EXPECT_NEAR(hit.penetration, 1e-5, 1e-9);
  EXPECT_EQ(result.clearance, 0);
  // Within the table tolerance it is contact, not a hit.
  const ArmCollisionChecker lenient(seed, kElbowBottom + 1e-5, {}, {.table_tolerance = 2e-5});
  EXPECT_TRUE(lenient.check(frames).hits.empty());
}

TEST(ArmCollision, LinkThroughARestingBox) {
  const RobotModel seed = robot("seed6r");
  // At q = 0 the forearm (link 3) runs up from (-70, 0, 210) to (-70, 0, 340) mm.
  const LinkFrames frames = linkFrames(seed, JointVector::Zero());
  const std::vector<ObjectSpec> objects = {
      box("block", Vector3(0.04, 0.04, 0.04), topAt(Vector3(-0.07, 0, 0.295))),
      box("far", Vector3(0.02, 0.02, 0.02), topAt(Vector3(0.3, 0.3, 0)))};
  ArmCollisionChecker checker(seed, -0.02, objects);
  ArmCheckResult result = checker.check(frames);
  ASSERT_EQ(result.hits.size(), 1u);
  EXPECT_EQ(result.hits[0].link, 3);
  EXPECT_EQ(result.hits[0].object, 0);
  // The forearm's axis through the box's centre: 20 mm to a side face plus the radius.
  EXPECT_NEAR(result.hits[0].penetration, 0.035, 1e-6);
  EXPECT_EQ(result.clearance, 0);
  // Moved away, it clears by the gap between the box and the forearm's surface.
  checker.setObjectPose(0, topAt(Vector3(-0.07 + 0.02 + 0.015 + 0.005, 0, 0.295)));
  result = checker.check(frames);
  EXPECT_TRUE(result.hits.empty());
  EXPECT_NEAR(result.clearance, 0.005, 1e-6);
  EXPECT_EQ(result.clearance_link, 3);
  EXPECT_EQ(result.clearance_object, 0);
  // A cutoff below it skips the pair: nothing is measured.
  result = checker.check(frames, {.distance_cutoff = 0.004});
  EXPECT_TRUE(std::isinf(result.clearance));
}

TEST(ArmCollision, TheFlangeEndIgnoresTheGrippedObjectOnly) {
  const RobotModel seed = robot("seed6r");
  const JointVector q = deg(10, 20, 30, 0, 40, 0);
  const LinkFrames frames = linkFrames(seed, q);
  // A 20 mm cube whose grasp frame is 5 mm up the tool axis from the TCP: the flange's face
  // is 5 mm into it.
  Pose X_WG = frames.tcp() * Pose(Eigen::Translation3d(0, 0, -0.005));
  const std::vector<ObjectSpec> objects = {box("cube", Vector3::Constant(0.02), X_WG)};
  const ArmCollisionChecker checker(seed, std::nullopt, objects);
  ArmCheckResult result = checker.check(frames);
  ASSERT_EQ(result.hits.size(), 1u);
  EXPECT_EQ(result.hits[0].link, 5);
  EXPECT_NEAR(result.hits[0].penetration, 0.005, 1e-4);
  EXPECT_TRUE(checker.check(frames, {.gripped = 0}).hits.empty());
  EXPECT_TRUE(checker.check(frames, {.held = 0}).hits.empty());
  // At the grasp frame the face only touches: not a hit even when not gripped.
  const std::vector<ObjectSpec> touching = {box("cube", Vector3::Constant(0.02), frames.tcp())};
  EXPECT_TRUE(ArmCollisionChecker(seed, std::nullopt, touching).check(frames).hits.empty());
}

Run simulateText(const std::string& text, const std::string& source) {
  auto task = parseTaskYaml(text, source);
  if (!task) throw std::runtime_error(task.error().message);
  // As `pickplace simulate` plans: without the planner's collision pass, so that the
  // simulator's own report of the contacts is what these tests read.
  PlanOptions plan_options;
  plan_options.check_collisions = false;
  auto plan = planProgram(*task, plan_options);
  if (!plan) throw std::runtime_error(plan.error().message);
  SimOptions options;
  options.record_samples = false;
  return simulate(*plan, options);
}

std::string violations(const Run& run) {
  std::string out;
  for (const SimEvent& v : run.violations) out += v.message + "\n";
  return out;
}

TEST(ArmCollisionSim, DefaultProgramHasNoLinkCollision) {
  const pickplace::Run run = simulateText(std::string(defaultTaskYaml()), "default");
  EXPECT_TRUE(run.ok()) << violations(run);
  // The closest a link comes to anything it may hit: finite, positive, named.
  EXPECT_GT(run.arm_clearance.distance, 0.005);
  EXPECT_LT(run.arm_clearance.distance, 0.5);
  EXPECT_NE(run.arm_clearance.link.find("link "), std::string::npos);
  EXPECT_FALSE(run.arm_clearance.obstacle.empty());
  std::cout << fmt::format("default program: arm clearance {:.1f} mm, {} to {} at t = {:.3f} s\n",
                           run.arm_clearance.distance * 1e3, run.arm_clearance.link,
                           run.arm_clearance.obstacle, run.arm_clearance.t);
}

TEST(ArmCollisionSim, EveryExampleHasNoLinkCollision) {
  const std::filesystem::path dir = std::filesystem::path(PICKPLACE_SOURCE_DIR) / "examples";
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    auto task = loadTaskFile(entry.path().string());
    ASSERT_TRUE(task) << task.error().message;
    auto plan = planProgram(*task);
    ASSERT_TRUE(plan) << plan.error().message;
    const pickplace::Run run = simulate(*plan, {.dt = 0, .record_samples = false});
    EXPECT_TRUE(run.ok()) << entry.path() << "\n" << violations(run);
    EXPECT_GT(run.arm_clearance.distance, 0) << entry.path();
    std::cout << fmt::format("{}: arm clearance {:.1f} mm, {} to {} at t = {:.3f} s\n",
                             entry.path().filename().string(), run.arm_clearance.distance * 1e3,
                             run.arm_clearance.link, run.arm_clearance.obstacle,
                             run.arm_clearance.t);
    ++count;
  }
  EXPECT_GE(count, 4);
}

TEST(ArmCollisionSim, ArmFoldedIntoTheTableFailsTheRunNamingTheLink) {
  // The TCP stays above the table (the planner's check passes), the elbow goes 10 mm into it.
  const pickplace::Run run = simulateText(R"(robot: seed6r
table: {z: -20}
objects:
  - {name: cube, size: [20, 20, 20], at: {xyz: [170, 0, 0], rpy: [180, 0, 0]}}
program:
  - movej: [0, 120, -90, 0, 0, 0]
  - movej: home
planning: {avoid_collisions: false}  # the straight moves, as the simulator must see them
)",
                                          "folded.yaml");
  ASSERT_FALSE(run.ok());
  const std::string text = violations(run);
  EXPECT_NE(text.find("link 2 (j2) hits the table (penetration 10.0 mm) at t = "),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("link 3 (j3) hits the table"), std::string::npos) << text;
  EXPECT_NE(text.find("in stage '"), std::string::npos) << text;
  EXPECT_EQ(run.arm_clearance.distance, 0);
  // One violation per link, obstacle and stage, however many steps it lasts: the deepest.
  EXPECT_LE(run.violations.size(), 4u) << text;
}

TEST(ArmCollisionSim, ArmThroughAnObjectFailsTheRun) {
  // The joint move from home to above the pick sweeps the forearm through a tall box beside it.
  const pickplace::Run run = simulateText(R"(robot: seed6r
table: {z: -20}
objects:
  - {name: cube, size: [20, 20, 20], at: {xyz: [170, 0, 0], rpy: [180, 0, 0]}}
  - {name: post, size: [40, 40, 360], at: {xyz: [-70, 0, 340], rpy: [180, 0, 0]}}
tasks:
  - pick: cube
    place: {xyz: [0, 170, 0], rpy: [180, 0, 0]}
    approach: 50
planning: {avoid_collisions: false}  # the straight moves, as the simulator must see them
)",
                                          "post.yaml");
  ASSERT_FALSE(run.ok());
  const std::string text = violations(run);
  EXPECT_NE(text.find("link 3 (j3) hits object 'post' (penetration "), std::string::npos) << text;
}

TEST(ArmCollisionRobotFile, LinkRadiusInTheFileUnits) {
  const std::string text = R"(name: test
units: {length: mm, angle: deg}
convention: modified
joints:
  - {alpha: 0, a: 0, d: 60, min: -180, max: 180, max_velocity: 90, max_acceleration: 180, max_jerk: 900, link_radius: 25}
  - {alpha: -90, a: 0, d: 0, offset: -90, min: -180, max: 180, max_velocity: 90, max_acceleration: 180, max_jerk: 900}
  - {alpha: 0, a: 150, d: 0, offset: -90, min: -180, max: 180, max_velocity: 90, max_acceleration: 180, max_jerk: 900, link_radius: 20}
  - {alpha: -90, a: 70, d: 130, min: -180, max: 180, max_velocity: 90, max_acceleration: 180, max_jerk: 900}
  - {alpha: 90, a: 0, d: 0, offset: 90, min: -180, max: 180, max_velocity: 90, max_acceleration: 180, max_jerk: 900}
  - {alpha: -90, a: 0, d: 90, min: -360, max: 360, max_velocity: 90, max_acceleration: 180, max_jerk: 900, link_radius: 10}
)";
  auto model = parseRobotYaml(text, "r.yaml");
  ASSERT_TRUE(model) << model.error().message;
  EXPECT_NEAR(model->joint(0).link_radius, 0.025, 1e-15);
  EXPECT_EQ(model->joint(1).link_radius, 0);
  const ArmCollisionModel arm(*model);
  EXPECT_NEAR(arm.linkRadius(0), 0.025, 1e-15);  // the base takes joint 1's
  EXPECT_NEAR(arm.linkRadius(3), 0.020, 1e-15);
  EXPECT_NEAR(arm.linkRadius(2), 0.015, 1e-15);  // the default
  EXPECT_NEAR(arm.linkRadius(6), 0.010, 1e-15);

  const std::string bad = [&] {
    std::string t = text;
    t.replace(t.find("link_radius: 20"), 15, "link_radius: -2");
    return t;
  }();
  auto refused = parseRobotYaml(bad, "r.yaml");
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("r.yaml:7:"), std::string::npos)
      << refused.error().message;
  EXPECT_NE(refused.error().message.find("joints[2].link_radius: must be > 0"), std::string::npos)
      << refused.error().message;
  std::string typo = text;
  typo.replace(typo.find("link_radius: 20"), 15, "link_raduis: 20");
  auto unknown = parseRobotYaml(typo, "r.yaml");
  ASSERT_FALSE(unknown);
  EXPECT_NE(unknown.error().message.find("link_raduis"), std::string::npos)
      << unknown.error().message;
}

// The planner passes over samples by the displacement bound (docs/collision.md): a clearance
// must never change by more than the bound allows. With the tool straight down (every grip and
// release) the flange cylinder stands upright, where r sqrt(1 - u_z^2) cancels and erred by up
// to 1.5e-8 r: 2.25e-10 m between two samples 5e-12 m apart. Tool-down poses at random places,
// nudged by up to 1e-9 rad per joint (and 1e-6 for the coarser end).
TEST(ArmCollision, ClearanceNeverChangesByMoreThanTheDisplacementBoundWithTheToolUpright) {
  const RobotModel seed = robot("seed6r");
  const IkSolver ik(seed);
  const ArmCollisionChecker checker(seed, -0.020, {});
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> x(0.12, 0.26), y(-0.12, 0.12), z(-0.01, 0.1);
  int poses = 0;
  double worst_excess = -1;
  for (int n = 0; n < 400; ++n) {
    const Pose X_WT =
        Pose(Eigen::Translation3d(x(rng), y(rng), z(rng))) * Pose(rotationFromRpy({kPi, 0, 0}));
    auto solution = ik.solveNearest(X_WT, deg(0, 30, 30, 0, 60, 0));
    if (!solution) continue;
    ++poses;
    const JointVector q = solution->q;
    const ArmCheckResult at_q = checker.check(linkFrames(seed, q));
    for (const double scale : {1e-12, 1e-11, 1e-9, 1e-6}) {
      JointVector dq;
      for (int i = 0; i < kDof; ++i) dq[i] = std::uniform_real_distribution<double>(-1, 1)(rng);
      const JointVector nudged = q + scale * dq;
      const ArmCheckResult there = checker.check(linkFrames(seed, nudged));
      const double change = std::abs(there.clearance - at_q.clearance);
      const double bound = checker.displacementBound(q, nudged, 0);
      // 1e-16 m: the rounding of the FK and of the heights themselves.
      EXPECT_LE(change, bound + 1e-16) << "pose " << n << ", nudge " << scale << " rad";
      worst_excess = std::max(worst_excess, change - bound);
    }
  }
  EXPECT_GT(poses, 300);
  std::cout << "tool-down poses " << poses << ", worst change beyond the bound " << worst_excess
            << " m\n";
}

}  // namespace
}  // namespace pickplace
