// The cell in the task file and the planner's collision pass (docs/collision.md): obstacles
// read as the issue writes them (the bottom-face centre of a box and a cylinder, z up, frames),
// the tool's solids and fingers, the robot file's self-collision exclusions; a plan through a
// post fails with the part, the obstacle, the time and the depth; an obstacle thinner than the
// step between two samples is found; self-collision of a folded arm; the examples plan clean
// and simulate without a violation.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>

#include "pickplace/collision/checker.hpp"
#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/formats/robot_file.hpp"
#include "pickplace/formats/task_file.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/program/planner.hpp"
#include "pickplace/sim/simulator.hpp"
#include "plan_helpers.hpp"
#include "test_helpers.hpp"

namespace pickplace {
namespace {

constexpr const char* kCell = R"(robot: seed6r
table: {z: -20}
frames:
  side: {xyz: [0, -100, 0], rpy: [0, 0, 90]}
objects:
  - {name: cube, size: [20, 20, 20], at: {xyz: [170, 0, 0]}}
obstacles:
  - {name: post,   box: [30, 30, 80],                   at: {xyz: [120, 120, -20]}}  # x, y, height
  - {name: pillar, cylinder: {radius: 15, height: 80},  at: {xyz: [0, 120, -20]}}
  - {name: ball,   sphere: {radius: 20},                at: {xyz: [100, -100, 150]}}
  - {name: slab,   box: [40, 20, 10], at: {xyz: [10, 0, 5], rpy: [0, 0, 90], frame: side}}
tasks:
  - pick: cube
    place: {xyz: [0, 170, 0]}
)";

TEST(CollisionCell, ObstaclesAreReadAsTheIssueWritesThem) {
  const TaskFile task = test::parse(kCell);
  ASSERT_EQ(task.obstacles.size(), 4u);
  const Obstacle& post = task.obstacles[0];
  EXPECT_EQ(post.name, "post");
  EXPECT_EQ(post.shape, Obstacle::Shape::Box);
  EXPECT_TRUE(post.size.isApprox(Vector3(0.030, 0.030, 0.080)));
  // `at` is the bottom face's centre, z up (not tool-down): the centre 40 mm above it.
  EXPECT_TRUE(post.X_WO.linear().isApprox(Rotation::Identity()));
  EXPECT_TRUE(obstacleCentre(post).translation().isApprox(Vector3(0.120, 0.120, 0.020)));
  const Obstacle& pillar = task.obstacles[1];
  EXPECT_EQ(pillar.shape, Obstacle::Shape::Cylinder);
  EXPECT_DOUBLE_EQ(pillar.radius, 0.015);
  EXPECT_DOUBLE_EQ(pillar.height, 0.080);
  const Obstacle& ball = task.obstacles[2];
  EXPECT_EQ(ball.shape, Obstacle::Shape::Sphere);
  EXPECT_TRUE(obstacleCentre(ball).translation().isApprox(Vector3(0.100, -0.100, 0.150)));
  // In a frame: side's origin at (0, -100, 0) turned 90 deg about z; (10, 0, 5) in it.
  const Obstacle& slab = task.obstacles[3];
  EXPECT_TRUE(slab.X_WO.translation().isApprox(Vector3(0, -0.090, 0.005)));
  EXPECT_TRUE(slab.X_WO.linear().isApprox(rotationFromRpy({0, 0, kPi})));
  const Cell cell = cellOf(task);
  EXPECT_EQ(cell.obstacles.size(), 4u);
  ASSERT_TRUE(cell.table_z);
  EXPECT_DOUBLE_EQ(*cell.table_z, -0.020);
}

TEST(CollisionCell, BadObstaclesAreRefusedWhereTheyAreWritten) {
  auto refuse = [](const std::string& obstacles, const std::string& message) {
    const std::string text =
        "robot: seed6r\nobjects:\n  - {name: cube, size: [20, 20, 20], at: {xyz: [170, 0, 0]}}\n"
        "obstacles:\n" +
        obstacles + "program:\n  - movej: home\n";
    auto task = parseTaskYaml(text, "t.yaml");
    ASSERT_FALSE(task) << obstacles;
    EXPECT_NE(task.error().message.find(message), std::string::npos) << task.error().message;
  };
  refuse("  - {name: post, box: [30, 0, 80], at: {xyz: [0, 0, 0]}}\n",
         "t.yaml:5:28: obstacles[0].box[1]: must be > 0, got 0");
  refuse("  - {name: post, box: [30, 30, 80]}\n", "obstacles[0].at: missing");
  refuse("  - {name: post, at: {xyz: [0, 0, 0]}}\n", "obstacles[0]: missing its shape");
  refuse("  - {name: post, box: [1, 1, 1], sphere: {radius: 2}, at: {xyz: [0, 0, 0]}}\n",
         "a solid has one shape");
  refuse("  - {name: cube, box: [1, 1, 1], at: {xyz: [0, 0, 0]}}\n", "names an object already");
  refuse(
      "  - {name: p, box: [1, 1, 1], at: {xyz: [0, 0, 0]}}\n"
      "  - {name: p, box: [1, 1, 1], at: {xyz: [0, 0, 0]}}\n",
      "a second obstacle named 'p'");
  refuse("  - {name: p, cylinder: {radius: 1}, at: {xyz: [0, 0, 0]}}\n",
         "obstacles[0].cylinder.height: missing");
  refuse("  - {name: p, mesh: no_such.stl, at: {xyz: [0, 0, 0]}}\n", "no mesh file");
  refuse("  - {name: p, bx: [1, 1, 1], at: {xyz: [0, 0, 0]}}\n", "unknown key 'bx'");
}

TEST(CollisionCell, MeshObstacleIsReadFromAnStlBesideTheTaskFile) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / fmt::format("pickplace_mesh_{}", ::getpid());
  std::filesystem::create_directories(dir);
  {
    // A 40 mm tetrahedron, ASCII STL.
    std::FILE* f = std::fopen((dir / "jig.stl").c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(
        "solid jig\n"
        "facet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 40 0\nvertex 40 0 0\nendloop\n"
        "endfacet\n"
        "facet normal 0 -1 0\nouter loop\nvertex 0 0 0\nvertex 40 0 0\nvertex 0 0 40\nendloop\n"
        "endfacet\n"
        "facet normal -1 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 40\nvertex 0 40 0\nendloop\n"
        "endfacet\n"
        "facet normal 1 1 1\nouter loop\nvertex 40 0 0\nvertex 0 40 0\nvertex 0 0 40\nendloop\n"
        "endfacet\n"
        "endsolid jig\n",
        f);
    std::fclose(f);
    std::FILE* t = std::fopen((dir / "cell.yaml").c_str(), "w");
    std::fputs(
        "robot: seed6r\nobstacles:\n"
        "  - {name: jig, mesh: jig.stl, at: {xyz: [0, -150, -20]}}\n"
        "program:\n  - movej: home\n",
        t);
    std::fclose(t);
  }
  auto task = loadTaskFile((dir / "cell.yaml").string());
  // A reader that opens no files (the studio's) refuses the mesh at its field, the file there.
  TaskReadOptions closed;
  closed.base_dir = dir.string();
  closed.opens_no_files = true;
  const std::string text =
      "robot: seed6r\nobstacles:\n  - {name: jig, mesh: jig.stl, at: {xyz: [0, -150, -20]}}\n"
      "program:\n  - movej: home\n";
  auto refused = parseTaskYaml(text, "cell.yaml", closed);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("cell.yaml:3:"), std::string::npos)
      << refused.error().message;
  EXPECT_NE(refused.error().message.find("this reader opens no files"), std::string::npos);
  auto robot_file =
      parseTaskYaml("robot: arm.urdf\nprogram:\n  - movej: home\n", "cell.yaml", closed);
  ASSERT_FALSE(robot_file);
  EXPECT_NE(robot_file.error().message.find("opens no files"), std::string::npos)
      << robot_file.error().message;
  closed.opens_no_files = false;  // the same reader, allowed to open files, reads it
  EXPECT_TRUE(parseTaskYaml(text, "cell.yaml", closed));
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(task) << task.error().message;
  ASSERT_EQ(task->obstacles.size(), 1u);
  const Obstacle& jig = task->obstacles[0];
  EXPECT_EQ(jig.shape, Obstacle::Shape::Mesh);
  EXPECT_EQ(jig.mesh.triangles.size(), 4u);
  double top = 0;
  for (const Vector3& v : jig.mesh.vertices) top = std::max(top, v.z());
  EXPECT_DOUBLE_EQ(top, 0.040);  // mm read as mm
  EXPECT_TRUE(jig.X_WO.translation().isApprox(Vector3(0, -0.150, -0.020)));
}

TEST(CollisionCell, ToolSolidsSitOnTheFlangeAndFingersFollowTheGripper) {
  const TaskFile task = test::parse(R"(robot: seed6r
tool:
  xyz: [0, 0, 60]
  geometry:
    - {name: body, box: [40, 60, 30], at: {xyz: [0, 0, 0]}}
    - {name: finger_left, box: [10, 8, 30], at: {xyz: [0, 6, 30]}, open: [0, 12, 0]}
    - {cylinder: {radius: 10, height: 20}, at: {xyz: [30, 0, 0], rpy: [0, 90, 0]}}
program:
  - movej: home
)");
  EXPECT_TRUE(task.robot.toolFrame().translation().isApprox(Vector3(0, 0, 0.060)));
  ASSERT_EQ(task.tool_geometry.shapes.size(), 3u);
  const ToolShape& body = task.tool_geometry.shapes[0];
  EXPECT_TRUE(body.X_FS.translation().isApprox(Vector3(0, 0, 0.015)));
  const ToolShape& finger = task.tool_geometry.shapes[1];
  EXPECT_TRUE(finger.at(1).translation().isApprox(Vector3(0, 0.006, 0.045)));
  EXPECT_TRUE(finger.at(0).translation().isApprox(Vector3(0, 0.018, 0.045)));
  EXPECT_TRUE(finger.at(0.5).translation().isApprox(Vector3(0, 0.012, 0.045)));
  EXPECT_EQ(task.tool_geometry.shapes[2].name, "tool shape 3");
  EXPECT_EQ(task.tool_geometry.shapes[2].shape, ToolShape::Shape::Cylinder);

  // A finger that opens into a post beside the flange: open it touches, closed it does not.
  Cell cell;
  Obstacle wall;
  wall.name = "wall";
  wall.size = Vector3(0.1, 0.01, 0.1);
  const LinkFrames frames = linkFrames(task.robot, JointVector::Zero());
  // In the flange frame: y from 15 to 25 mm, z from 0 to 100 mm; the open finger spans y 14 to
  // 22 mm, the closed one 2 to 10 mm.
  wall.X_WO.linear() = frames.flange().linear();
  wall.X_WO.translation() = frames.flange() * Vector3(0, 0.020, 0);
  cell.obstacles = {wall};
  const ArmCollisionChecker arm(task.robot, cell, task.tool_geometry);
  ArmQuery open, closed;
  open.gripper_closed = 0;
  closed.gripper_closed = 1;
  auto fingerHits = [&](const ArmQuery& query) {
    for (const ArmHit& hit : arm.check(frames, query).hits) {
      if (hit.part.kind == ArmPart::Kind::Tool && hit.part.index == 1) return true;
    }
    return false;
  };
  EXPECT_TRUE(fingerHits(open));
  EXPECT_FALSE(fingerHits(closed));
  EXPECT_EQ(arm.partLabel({ArmPart::Kind::Tool, 1}), "tool 'finger_left'");
}

TEST(CollisionCell, RobotFileListsSelfPairsToIgnore) {
  const std::string text = R"(name: r
units: {length: mm, angle: deg}
convention: modified
joints:
  - {name: j1, alpha:   0, a:   0, d:  60, offset:   0, min: -180, max: 180, max_velocity: 120, max_acceleration: 360, max_jerk: 3600}
  - {name: j2, alpha: -90, a:   0, d:   0, offset: -90, min: -180, max: 180, max_velocity: 120, max_acceleration: 360, max_jerk: 3600}
  - {name: j3, alpha:   0, a: 150, d:   0, offset: -90, min: -180, max: 180, max_velocity: 120, max_acceleration: 360, max_jerk: 3600}
  - {name: j4, alpha: -90, a:  70, d: 130, offset:   0, min: -180, max: 180, max_velocity: 180, max_acceleration: 720, max_jerk: 7200}
  - {name: j5, alpha:  90, a:   0, d:   0, offset:  90, min: -180, max: 180, max_velocity: 180, max_acceleration: 720, max_jerk: 7200}
  - {name: j6, alpha: -90, a:   0, d:  90, offset:   0, min: -360, max: 360, max_velocity: 180, max_acceleration: 720, max_jerk: 7200}
collision: {ignore: [[0, 3], [5, 2]]}
)";
  auto robot = parseRobotYaml(text, "r.yaml");
  ASSERT_TRUE(robot) << robot.error().message;
  ASSERT_EQ(robot->spec().collision_ignore.size(), 2u);
  const ArmCollisionChecker ignoring(*robot, Cell{}, ToolGeometry{});
  const ArmCollisionChecker plain(test::robot("seed6r"), Cell{}, ToolGeometry{});
  EXPECT_TRUE(plain.selfPairChecked(0, 3));
  EXPECT_FALSE(ignoring.selfPairChecked(0, 3));
  EXPECT_FALSE(ignoring.selfPairChecked(2, 5));
  EXPECT_TRUE(ignoring.selfPairChecked(2, 6) == plain.selfPairChecked(2, 6));
  // Adjacent links are never a pair.
  for (int k = 0; k < kDof; ++k) EXPECT_FALSE(plain.selfPairChecked(k, k + 1)) << k;

  auto bad = parseRobotYaml(
      text.substr(0, text.find("collision")) + "collision: {ignore: [[0, 9]]}\n", "r.yaml");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("collision.ignore[0][1]: expected a link number from 0 "
                                     "(base) to 6, got 9"),
            std::string::npos)
      << bad.error().message;
}

TEST(CollisionCell, FoldedArmHitsItself) {
  const RobotModel robot = test::robot("seed6r");
  const CollisionChecker checker(robot, Cell{}, ToolGeometry{});
  EXPECT_FALSE(checker.collides(JointVector::Zero()));
  // Elbow folded back on the upper arm: the forearm comes down through the base column.
  JointVector folded;
  folded << 0, 0, 170, 0, 0, 0;
  folded *= kDegToRad;
  const ArmCheckResult result = checker.check(folded);
  bool self = false;
  for (const ArmHit& hit : result.hits) {
    if (hit.body.kind == CellBody::Kind::Link) self = true;
  }
  EXPECT_TRUE(self) << "self clearance " << result.self_clearance;
  EXPECT_TRUE(checker.collides(folded));
  EXPECT_LT(checker.clearance(folded), 0);
  EXPECT_GT(checker.clearance(JointVector::Zero()), 0);
}

TEST(CollisionPlan, PlanThroughAPostFailsNamingPartObstacleTimeAndDepth) {
  TaskFile task = test::parse(R"(robot: seed6r
table: {z: -20}
objects:
  - {name: cube, size: [20, 20, 20], at: {xyz: [170, 0, 0]}}
obstacles:
  - {name: post, box: [30, 30, 120], at: {xyz: [120, 120, -20]}}
tasks:
  - pick: cube
    place: {xyz: [0, 170, 0]}
    approach: 50
planning: {avoid_collisions: false}  # the straight joint move, as it is, through the post
)");
  std::vector<PlanCollision> collisions;
  PlanOptions options;
  options.collisions_out = &collisions;
  auto plan = planProgram(task, options);
  ASSERT_FALSE(plan);
  EXPECT_EQ(plan.error().kind, ErrorKind::Collision);
  const std::string& message = plan.error().message;
  EXPECT_NE(message.find("task 1 (pick cube): "), std::string::npos) << message;
  EXPECT_NE(message.find("hits obstacle 'post' (penetration "), std::string::npos) << message;
  EXPECT_NE(message.find(" s in stage '"), std::string::npos) << message;
  ASSERT_FALSE(collisions.empty());
  bool post = false;
  for (const PlanCollision& c : collisions) {
    if (c.obstacle != "post") continue;
    post = true;
    EXPECT_GT(c.depth_m, 0.001);
    EXPECT_GE(c.t_s, c.first_t_s);
    EXPECT_FALSE(c.part.empty());
  }
  EXPECT_TRUE(post);
  ASSERT_TRUE(plan.error().location.stage);
  ASSERT_TRUE(plan.error().location.time_s);
  // Without the pass the same program plans, and the simulator reports the same contacts: each
  // violation names the part, as deep and from the same time as the plan's collision.
  options.check_collisions = false;
  auto unchecked = planProgram(task, options);
  ASSERT_TRUE(unchecked) << unchecked.error().message;
  // Kept as checked (colliding_plan_out): the same failure, and the very plan of the unchecked
  // run with the collisions in its report and a clearance of 0 at the first contact.
  PlanOptions keep;
  std::vector<PlanCollision> kept_collisions;
  std::optional<Plan> kept;
  keep.collisions_out = &kept_collisions;
  keep.colliding_plan_out = &kept;
  auto failed = planProgram(task, keep);
  ASSERT_FALSE(failed);
  EXPECT_EQ(failed.error().message, message);
  ASSERT_TRUE(kept.has_value());
  const PlanSamples kept_samples(*kept), unchecked_samples(*unchecked);
  ASSERT_EQ(kept_samples.size(), unchecked_samples.size());
  for (size_t k = 0; k < kept_samples.size(); ++k) {
    ASSERT_EQ(kept_samples[k].t, unchecked_samples[k].t);
    ASSERT_EQ(kept_samples[k].q, unchecked_samples[k].q) << "sample " << k;
  }
  EXPECT_EQ(kept->report.cycle_time_s, unchecked->report.cycle_time_s);
  EXPECT_EQ(kept->report.peak_speed_fraction, unchecked->report.peak_speed_fraction);
  EXPECT_EQ(kept->report.min_manipulability, unchecked->report.min_manipulability);
  EXPECT_EQ(kept_samples.allGripper(), unchecked_samples.allGripper());
  ASSERT_EQ(kept->report.collisions.size(), collisions.size());
  EXPECT_EQ(kept_collisions.size(), collisions.size());
  EXPECT_EQ(kept->report.clearance.distance_m, 0.0);
  EXPECT_TRUE(unchecked->report.collisions.empty());
  // A clean plan hands nothing out.
  options.check_collisions = true;
  std::optional<Plan> none;
  PlanOptions clean_keep;
  clean_keep.colliding_plan_out = &none;
  TaskFile clean = task;
  clean.obstacles.clear();
  EXPECT_TRUE(planProgram(clean, clean_keep));
  EXPECT_FALSE(none.has_value());
  const pickplace::Run run = simulate(*unchecked);
  ASSERT_FALSE(run.violations.empty());
  for (const PlanCollision& c : collisions) {
    const auto same = std::find_if(run.violations.begin(), run.violations.end(),
                                   [&](const SimEvent& v) { return v.part == c.part; });
    ASSERT_NE(same, run.violations.end()) << c.part << " is in no violation";
    EXPECT_EQ(same->object, c.obstacle);
    EXPECT_NE(same->message.find(c.part), std::string::npos) << same->message;
    EXPECT_GT(same->depth, 0.001);
    EXPECT_NEAR(same->depth, c.depth_m, 0.002);  // the plan also checks between samples
    EXPECT_LE(same->t, c.t_s);
    EXPECT_GE(same->contact_to, c.t_s - 1e-9);
    EXPECT_LE(same->contact_to, unchecked->trajectory.duration());
  }
}

TEST(CollisionPlan, ThinPlateBetweenTwoSamplesIsFound) {
  // The stretched arm swings about joint 1 at its full speed, sampled every 100 ms: the flange
  // moves ~60 mm between two samples. A 1 mm plate across the flange's path, placed where no
  // sample touches it, must still fail the plan: the check between samples finds it.
  TaskFile task = test::parse(R"(robot: seed6r
home: [-90, 90, 0, 0, 0, 0]
motion: {dt: 0.1, joint: {profile: lspb, speed: 1}}
program:
  - movej: [90, 90, 0, 0, 0, 0]
)");
  PlanOptions off;
  off.check_collisions = false;
  auto unchecked = planProgram(task, off);
  ASSERT_TRUE(unchecked) << unchecked.error().message;
  JointVector stretched;
  stretched << 0, kPi / 2, 0, 0, 0, 0;
  const Vector3 tip = linkFrames(task.robot, stretched).flange().translation();
  const double radius = std::hypot(tip.x(), tip.y());
  int between = 0;
  for (double azimuth = -60; azimuth <= 60 && between == 0; azimuth += 0.5) {
    const double phi = azimuth * kDegToRad;
    Obstacle plate;
    plate.name = "plate";
    plate.size = Vector3(0.020, 0.001, 0.060);  // radial, 1 mm thick, 60 mm high
    plate.X_WO.linear() = rotationFromRpy({0, 0, phi});
    plate.X_WO.translation() = Vector3((radius - 0.005) * std::cos(phi),
                                       (radius - 0.005) * std::sin(phi), tip.z() - 0.030);
    task.obstacles = {plate};
    const CollisionChecker checker(task.robot, cellOf(task), task.tool_geometry);
    bool sample_hit = false;
    for (const TrajectorySample& sample : PlanSamples(*unchecked).all()) {
      sample_hit = sample_hit || checker.collides(sample.q);
    }
    if (sample_hit) continue;
    ++between;
    task.planning.avoid_collisions = false;  // the straight move must fail, not be routed
    auto plan = planProgram(task);
    ASSERT_FALSE(plan) << "a plate at " << azimuth << " deg between two samples is missed";
    EXPECT_EQ(plan.error().kind, ErrorKind::Collision);
    EXPECT_NE(plan.error().message.find("hits obstacle 'plate'"), std::string::npos)
        << plan.error().message;
  }
  EXPECT_EQ(between, 1) << "no azimuth puts the plate between two samples";
}

TEST(CollisionPlan, DefaultProgramPlansWithAClearance) {
  auto task = defaultTask();
  ASSERT_TRUE(task);
  const Plan plan = test::planOk(*task);
  EXPECT_TRUE(plan.report.collisions.empty());
  // The flange face 20 mm above the table while it grips the 20 mm cube (as the simulator).
  EXPECT_NEAR(plan.report.clearance.distance_m, 0.020, 1e-6);
  EXPECT_EQ(plan.report.clearance.obstacle, "table");
}

TEST(CollisionPlan, ExampleCellsPlanCleanAndSimulateWithoutViolation) {
  for (const char* name : {"post_cell.yaml", "shelf_cell.yaml"}) {
    const std::string path = std::string(PICKPLACE_SOURCE_DIR) + "/examples/" + name;
    auto task = loadTaskFile(path);
    ASSERT_TRUE(task) << task.error().message;
    EXPECT_FALSE(task->obstacles.empty()) << name;
    auto plan = planProgram(*task);
    ASSERT_TRUE(plan) << name << ": " << plan.error().message;
    EXPECT_TRUE(plan->report.collisions.empty());
    EXPECT_GT(plan->report.clearance.distance_m, 0.002) << name;
    const pickplace::Run run = simulate(*plan);
    EXPECT_TRUE(run.ok()) << name << ": "
                          << (run.violations.empty() ? "" : run.violations[0].message);
  }
}

// The pass checks a sample only where the margin of the check before does not cover it; the
// report must be the one of checking every sample: the same failure or success, the same
// collisions (part, obstacle, stage, times, depth) and the same closest approach. Over the
// examples and seeded random cells of boxes and balls, colliding or not.
TEST(CollisionPlan, CheckingByMarginReportsWhatCheckingEverySampleDoes) {
  struct Case {
    std::string name;
    TaskFile task;
  };
  std::vector<Case> cases;
  auto task = defaultTask();
  ASSERT_TRUE(task);
  cases.push_back({"default program", *task});
  // (Not the shelf: its route search has a time limit, which a slow sanitizer build may reach.)
  for (const char* name :
       {"post_cell.yaml", "pallet.yaml", "multi_object.yaml", "pick_place_zones.yaml"}) {
    auto file = loadTaskFile(std::string(PICKPLACE_SOURCE_DIR) + "/examples/" + name);
    ASSERT_TRUE(file) << file.error().message;
    cases.push_back({name, *file});
  }
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> x(-0.25, 0.25), z(-0.02, 0.25), size(0.01, 0.08);
  // 20 cells (4 of them collide), 200 with PICKPLACE_DEEP=1: a colliding plan is slow under ASan.
  const char* deep = std::getenv("PICKPLACE_DEEP");
  const int cells = deep != nullptr && std::string(deep) == "1" ? 200 : 20;
  for (int n = 0; n < cells; ++n) {
    TaskFile cell = *task;
    cell.planning.avoid_collisions = false;  // the straight moves, colliding or not
    const int count = 1 + n % 3;
    for (int i = 0; i < count; ++i) {
      Obstacle o;
      o.name = fmt::format("o{}", i);
      if (rng() % 2 == 0) {
        o.shape = Obstacle::Shape::Sphere;
        o.radius = size(rng) / 2;
      } else {
        o.size = Vector3(size(rng), size(rng), size(rng));
        o.X_WO.linear() = rotationFromRpy({0, 0, x(rng) * 4});
      }
      o.X_WO.translation() = Vector3(x(rng), x(rng), z(rng));
      cell.obstacles.push_back(o);
    }
    cases.push_back({fmt::format("random cell {}", n), cell});
  }
  int colliding = 0, clean = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    std::vector<PlanCollision> every_hit, margin_hit;
    PlanOptions every, margin;
    every.collision_check_every_sample = true;
    every.collisions_out = &every_hit;
    margin.collisions_out = &margin_hit;
    auto reference = planProgram(c.task, every);
    auto plan = planProgram(c.task, margin);
    ASSERT_EQ(reference.has_value(), plan.has_value());
    ASSERT_EQ(every_hit.size(), margin_hit.size());
    for (size_t i = 0; i < every_hit.size(); ++i) {
      EXPECT_EQ(every_hit[i].stage, margin_hit[i].stage);
      EXPECT_EQ(every_hit[i].part, margin_hit[i].part);
      EXPECT_EQ(every_hit[i].obstacle, margin_hit[i].obstacle);
      EXPECT_EQ(every_hit[i].t_s, margin_hit[i].t_s);
      EXPECT_EQ(every_hit[i].first_t_s, margin_hit[i].first_t_s);
      EXPECT_EQ(every_hit[i].last_t_s, margin_hit[i].last_t_s);
      EXPECT_EQ(every_hit[i].depth_m, margin_hit[i].depth_m);
    }
    if (!plan) {
      EXPECT_EQ(reference.error().message, plan.error().message);
      colliding += plan.error().kind == ErrorKind::Collision;
      continue;
    }
    ++clean;
    const PlanClearance& a = reference->report.clearance;
    const PlanClearance& b = plan->report.clearance;
    EXPECT_EQ(a.distance_m, b.distance_m);
    EXPECT_EQ(a.part, b.part);
    EXPECT_EQ(a.obstacle, b.obstacle);
    EXPECT_EQ(a.t_s, b.t_s);
    EXPECT_EQ(a.stage, b.stage);
  }
  // Both kinds are covered.
  EXPECT_GE(colliding, 3);
  EXPECT_GE(clean, 10);
}

}  // namespace
}  // namespace pickplace
