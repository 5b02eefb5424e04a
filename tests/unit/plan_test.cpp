// The planner and the simulator: the report's example end to end, multi-object, pallet and
// stacking programs, the explicit program form, and every check's failure.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <string>

#include "pickplace/core/rotation.hpp"
#include "pickplace/formats/plan_json.hpp"
#include "pickplace/formats/task_file.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/program/planner.hpp"
#include "pickplace/sim/simulator.hpp"
#include "plan_helpers.hpp"

namespace pickplace {
namespace {

using test::parse;
using test::planOk;

std::string planError(const std::string& text) {
  auto plan = planProgram(parse(text));
  EXPECT_FALSE(plan) << "planned although it should not";
  return plan ? std::string() : plan.error().message;
}

const ObjectResult& objectNamed(const Run& run, const std::string& name) {
  for (const auto& o : run.objects) {
    if (o.name == name) return o;
  }
  throw std::runtime_error("no object " + name);
}

bool hasEvent(const Run& run, SimEvent::Kind kind, const std::string& fragment) {
  for (const auto& e : run.events) {
    if (e.kind == kind && e.message.find(fragment) != std::string::npos) return true;
  }
  return false;
}

/// Every sample within position, velocity and acceleration limits; time increasing.
void expectWithinLimits(const Plan& plan) {
  const RobotModel& model = plan.task.robot;
  const PlanSamples samples(plan);
  for (size_t k = 0; k < samples.size(); ++k) {
    const TrajectorySample s = samples[k];
    ASSERT_TRUE(model.withinLimits(s.q, 1e-9)) << "t = " << s.t;
    for (int i = 0; i < kDof; ++i) {
      ASSERT_LE(std::abs(s.qd[i]), model.limits(i).max_velocity * (1 + 1e-9)) << "t = " << s.t;
      ASSERT_LE(std::abs(s.qdd[i]), model.limits(i).max_acceleration * (1 + 1e-9));
    }
    if (k > 0) {
      ASSERT_GT(s.t, samples.time(k - 1));
    }
  }
}

TEST(Plan, ReportExampleEndToEnd) {
  auto task = defaultTask();
  ASSERT_TRUE(task) << task.error().message;
  const Plan plan = planOk(*task);
  const std::vector<TrajectorySample> samples = PlanSamples(plan).all();
  const std::vector<double> gripper = PlanSamples(plan).allGripper();
  const std::vector<StageKind> kinds = {StageKind::Ptp,     StageKind::Lin, StageKind::Grip,
                                        StageKind::Lin,     StageKind::Ptp, StageKind::Lin,
                                        StageKind::Release, StageKind::Lin, StageKind::Ptp};
  ASSERT_EQ(plan.stages.size(), kinds.size());
  for (size_t i = 0; i < kinds.size(); ++i) {
    EXPECT_EQ(plan.stages[i].kind, kinds[i]) << i;
  }
  EXPECT_EQ(plan.stages[0].name, "above pick");
  EXPECT_EQ(plan.stages[8].name, "home");
  EXPECT_EQ(plan.stages[8].task, -1);
  EXPECT_EQ(plan.stages[1].task, 0);

  // Home at the start and the end.
  EXPECT_TRUE(samples.front().q.isZero(1e-12));
  EXPECT_NEAR((samples.back().q - task->home).cwiseAbs().maxCoeff(), 0, 1e-9);
  EXPECT_DOUBLE_EQ(plan.report.cycle_time_s, samples.back().t);

  // Every stage boundary is a sample, stages chain without gaps.
  for (size_t i = 0; i < plan.stages.size(); ++i) {
    const Stage& s = plan.stages[i];
    EXPECT_DOUBLE_EQ(samples[static_cast<size_t>(s.first_sample)].t, s.start_s);
    EXPECT_DOUBLE_EQ(samples[static_cast<size_t>(s.last_sample)].t, s.end_s);
    if (i > 0) {
      EXPECT_DOUBLE_EQ(s.start_s, plan.stages[i - 1].end_s);
    }
  }

  // The TCP reaches the pick and place poses exactly (grasp frames: tool pointing down).
  const Pose pick = task->objects[0].X_WG;
  const Pose place = task->tasks[0].X_WG_place;
  const auto at = [&](const Stage& s) { return samples[static_cast<size_t>(s.last_sample)].X_WT; };
  EXPECT_LT((at(plan.stages[1]).translation() - pick.translation()).norm(), 1e-9);
  EXPECT_LT(rotationAngleBetween(at(plan.stages[1]).linear(), pick.linear()), 1e-9);
  EXPECT_LT((at(plan.stages[5]).translation() - place.translation()).norm(), 1e-9);
  EXPECT_LT(rotationAngleBetween(at(plan.stages[5]).linear(), place.linear()), 1e-9);
  // 50 mm above them before and after.
  EXPECT_NEAR(at(plan.stages[0]).translation().z(), 0.050, 1e-9);
  EXPECT_NEAR(at(plan.stages[3]).translation().z(), 0.050, 1e-9);
  EXPECT_NEAR(at(plan.stages[7]).translation().z(), 0.050, 1e-9);

  // LIN stages are straight, vertical, at constant orientation; FK agrees with the samples.
  for (const size_t i : {1u, 3u, 5u, 7u}) {
    const Stage& s = plan.stages[i];
    const Pose& a = samples[static_cast<size_t>(s.first_sample)].X_WT;
    const Pose& b = samples[static_cast<size_t>(s.last_sample)].X_WT;
    const Vector3 u = (b.translation() - a.translation()).normalized();
    EXPECT_NEAR(std::abs(u.z()), 1, 1e-9);
    for (int k = s.first_sample; k <= s.last_sample; ++k) {
      const auto& sample = samples[static_cast<size_t>(k)];
      const Vector3 d = sample.X_WT.translation() - a.translation();
      ASSERT_LT((d - d.dot(u) * u).norm(), 1e-6) << "stage " << s.name << " t " << sample.t;
      ASSERT_LT(rotationAngleBetween(sample.X_WT.linear(), a.linear()), 1e-6);
      ASSERT_TRUE(forwardKinematics(plan.task.robot, sample.q).isApprox(sample.X_WT, 1e-12));
    }
  }
  expectWithinLimits(plan);
  // speed 0.5: the leading joint of each PTP cruises at half its limit, none faster.
  double peak = 0;
  for (double f : plan.report.peak_speed_fraction) peak = std::max(peak, f);
  EXPECT_NEAR(peak, 0.5, 1e-9);
  EXPECT_GT(plan.report.min_manipulability, 0);
  EXPECT_NEAR(plan.report.min_table_clearance, 0, 1e-9);  // the cube sets down on the table
  ASSERT_EQ(plan.events.size(), 2u);
  EXPECT_EQ(plan.events[0].kind, GripperEvent::Kind::Close);
  EXPECT_DOUBLE_EQ(plan.events[0].end_s - plan.events[0].start_s, 0.5);
  // The gripper is closed from the end of the grip to the start of the release.
  for (size_t k = 0; k < samples.size(); ++k) {
    const double t = samples[k].t;
    if (t > plan.events[0].end_s + 1e-9 && t < plan.events[1].start_s - 1e-9) {
      ASSERT_EQ(gripper[k], 1.0);
    }
    if (t < plan.events[0].start_s - 1e-9 || t > plan.events[1].end_s + 1e-9) {
      ASSERT_EQ(gripper[k], 0.0);
    }
  }

  // The simulation: the cube ends at the place pose, resting on the table.
  const pickplace::Run run = simulate(plan);
  EXPECT_TRUE(run.ok());
  EXPECT_EQ(run.warnings, 0);
  const ObjectResult& cube = objectNamed(run, "cube");
  EXPECT_LT((cube.final_pose.translation() - place.translation()).norm(), 1e-9);
  EXPECT_LT(rotationAngleBetween(cube.final_pose.linear(), place.linear()), 1e-9);
  EXPECT_EQ(cube.resting_on, "table");
  EXPECT_TRUE(hasEvent(run, SimEvent::Kind::Attach, "'cube' attached"));
  EXPECT_TRUE(hasEvent(run, SimEvent::Kind::Release, "'cube' released on the table"));
  ASSERT_FALSE(run.samples.empty());
  EXPECT_EQ(run.samples.back().held, -1);

  // JSON: the keys later checks rely on.
  const auto json = planToJson(plan);
  EXPECT_DOUBLE_EQ(json["cycle_time_s"].get<double>(), plan.report.cycle_time_s);
  EXPECT_EQ(json["stages"][1]["kind"], "lin");
  EXPECT_EQ(json["stages"][1]["name"], "approach pick");
  EXPECT_TRUE(json["stages"][1].contains("start_s") && json["stages"][1].contains("end_s"));
  const auto run_json = runToJson(run);
  EXPECT_EQ(run_json["objects"][0]["name"], "cube");
  EXPECT_NEAR(run_json["objects"][0]["final_pose"]["matrix"][1][3].get<double>(), 0.170, 1e-9);
  EXPECT_EQ(run_json["objects"][0]["final_pose"]["matrix"].size(), 4u);
  EXPECT_FALSE(run_json["events"].empty());
}

TEST(Plan, EmptyTextIsTheDefaultProgram) {
  auto plan = planTaskText("  \n", "request");
  ASSERT_TRUE(plan) << plan.error().message;
  EXPECT_EQ(plan->stages.size(), 9u);
  auto json_plan = planTaskText(
      R"({"objects": [{"name": "c", "size": [20, 20, 20], "at": {"xyz": [170, 0, 0]}}],
          "tasks": [{"pick": "c", "place": {"xyz": [0, 170, 0]}}]})",
      "request");
  ASSERT_TRUE(json_plan) << json_plan.error().message;
  EXPECT_NEAR(json_plan->report.cycle_time_s, plan->report.cycle_time_s, 1e-9);
}

const std::string kCube = R"(
objects:
  - {name: cube, size: [20, 20, 20], at: {xyz: [170, 0, 0]}}
)";

TEST(Plan, UnreachableApproachPointNamesTaskStageAndDistance) {
  const std::string message = planError(R"(
objects:
  - {name: cube, size: [20, 20, 20], at: {xyz: [600, 0, 0]}}
tasks:
  - {pick: cube, place: {xyz: [0, 170, 0]}}
)");
  EXPECT_NE(message.find("task 1 (pick cube), stage 'above pick': the approach point above the "
                         "pick is out of reach by"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find(" mm"), std::string::npos) << message;
}

TEST(Plan, UnreachablePlaceNamesTheSecondTask) {
  const std::string message = planError(kCube + R"(
  - {name: ball, size: [20, 20, 20], at: {xyz: [150, -60, 0]}}
tasks:
  - {pick: cube, place: {xyz: [0, 170, 0]}}
  - {name: move ball, pick: ball, place: {xyz: [0, -500, 0]}}
)");
  EXPECT_NE(message.find("task 2 (move ball), stage 'above place'"), std::string::npos) << message;
  EXPECT_NE(message.find("out of reach"), std::string::npos) << message;
}

TEST(Plan, HeldObjectBelowTheTableIsRefused) {
  // The place pose puts the cube's bottom 10 mm into the table (table at -20 mm by default).
  const std::string message = planError(kCube + R"(
tasks:
  - {pick: cube, place: {xyz: [0, 170, -10]}}
)");
  EXPECT_NE(message.find("task 1 (pick cube), stage 'approach place': the held object 'cube' "
                         "goes 10.0 mm below the table top"),
            std::string::npos)
      << message;
}

TEST(Plan, TcpBelowTheTableIsRefused) {
  const std::string message = planError(kCube + R"(
table: {z: 10}
tasks:
  - {pick: cube, place: {xyz: [0, 170, 30]}}
)");
  EXPECT_NE(message.find("stage 'approach pick': the TCP goes"), std::string::npos) << message;
}

TEST(Plan, EveryProfileStaysWithinTheLimits) {
  for (const char* joint : {"cubic", "quintic", "lspb", "scurve"}) {
    for (const char* linear : {"lspb", "scurve"}) {
      const TaskFile task = parse(kCube + fmt::format(R"(
tasks:
  - {{pick: cube, place: {{xyz: [0, 170, 0]}}}}
motion:
  joint: {{profile: {}, speed: 0.8}}
  linear: {{profile: {}, speed: 150}}
)",
                                                      joint, linear));
      const Plan plan = planOk(task);
      SCOPED_TRACE(std::string(joint) + "/" + linear);
      expectWithinLimits(plan);
      const pickplace::Run run = simulate(plan, SimOptions{0, false});
      EXPECT_TRUE(run.ok());
      EXPECT_LT((objectNamed(run, "cube").final_pose.translation() - Vector3(0, 0.170, 0)).norm(),
                1e-9);
    }
  }
}

TEST(Plan, ReportBlendFractionKeepsLimits) {
  const TaskFile task = parse(kCube + R"(
tasks:
  - {pick: cube, place: {xyz: [0, 170, 0]}}
motion:
  joint: {profile: lspb, speed: 1, blend: 0.2}
)");
  const Plan plan = planOk(task);
  expectWithinLimits(plan);
  // Every joint accelerates for 0.2 of the move and decelerates for 0.2.
  const Stage& ptp = plan.stages[0];
  const PlanSamples samples(plan);
  int accelerating = 0, total = 0;
  for (int k = ptp.first_sample; k < ptp.last_sample; ++k) {
    ++total;
    if (samples[static_cast<size_t>(k)].qdd.norm() > 1e-9) ++accelerating;
  }
  EXPECT_NEAR(static_cast<double>(accelerating) / total, 0.4, 0.01);  // two blends of 0.2
}

TEST(Plan, MultiObjectAndStacking) {
  const TaskFile task = parse(R"(
objects:
  - {name: red, size: [20, 20, 20], at: {xyz: [170, 0, 0]}}
  - {name: blue, size: [20, 20, 20], at: {xyz: [150, -80, 0]}}
  - {name: lid, size: [20, 20, 10], at: {xyz: [120, 100, -10]}}
tasks:
  - {pick: red, place: {xyz: [0, 170, 0]}}
  - {pick: blue, place: {on: red}}
  - {pick: lid, place: {on: blue}, approach: 30}
)");
  const Plan plan = planOk(task);
  EXPECT_EQ(plan.stages.size(), 3 * 8 + 1u);
  EXPECT_EQ(plan.stages[8].context, "task 2 (pick blue)");
  expectWithinLimits(plan);
  const pickplace::Run run = simulate(plan);
  EXPECT_TRUE(run.ok());
  EXPECT_EQ(run.warnings, 0);
  EXPECT_EQ(objectNamed(run, "red").resting_on, "table");
  EXPECT_EQ(objectNamed(run, "blue").resting_on, "red");
  EXPECT_EQ(objectNamed(run, "lid").resting_on, "blue");
  EXPECT_LT((objectNamed(run, "blue").final_pose.translation() - Vector3(0, 0.170, 0.020)).norm(),
            1e-9);
  EXPECT_LT((objectNamed(run, "lid").final_pose.translation() - Vector3(0, 0.170, 0.030)).norm(),
            1e-9);
}

TEST(Plan, PalletFromAStack) {
  // A 2-layer stack of four boxes unloaded from the top onto a 2 x 2 pallet.
  const TaskFile task = parse(R"(
objects:
  - name: box
    size: [20, 20, 20]
    at: {xyz: [160, -40, 0]}
    pattern: {rows: 1, columns: 2, layers: 2, pitch: [0, 30, 20]}
tasks:
  - pick: box
    place: {xyz: [-20, 150, 0]}
    pallet: {rows: 2, columns: 2, pitch: [40, 40]}
    approach: 40
)");
  ASSERT_EQ(task.tasks.size(), 4u);
  const Plan plan = planOk(task);
  expectWithinLimits(plan);
  const pickplace::Run run = simulate(plan);
  EXPECT_TRUE(run.ok()) << (run.violations.empty() ? "" : run.violations[0].message);
  EXPECT_EQ(run.warnings, 0);
  const Vector3 slots[] = {
      {-0.020, 0.150, 0}, {-0.020, 0.190, 0}, {0.020, 0.150, 0}, {0.020, 0.190, 0}};
  for (int i = 0; i < 4; ++i) {
    const ObjectResult& box = objectNamed(run, "box" + std::to_string(i + 1));
    EXPECT_LT((box.final_pose.translation() - slots[i]).norm(), 1e-9) << box.name;
    EXPECT_EQ(box.resting_on, "table") << box.name;
  }
}

TEST(Plan, PickingFromUnderAStackWarns) {
  const TaskFile task = parse(R"(
objects:
  - name: box
    size: [20, 20, 20]
    at: {xyz: [170, 0, 0]}
    pattern: {layers: 2, pitch: [0, 0, 20]}
tasks:
  - {pick: box2, place: {xyz: [0, 170, 0]}}
)");
  // box1 sits on box2: the LIN down to box2 runs the TCP into box1. The planner's collision
  // pass refuses it; planned without it (as `simulate` plans), the run fails on it.
  auto refused = planProgram(task);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().kind, ErrorKind::Collision);
  EXPECT_NE(refused.error().message.find("hits object 'box1'"), std::string::npos)
      << refused.error().message;
  PlanOptions unchecked;
  unchecked.check_collisions = false;
  auto plan = planProgram(task, unchecked);
  ASSERT_TRUE(plan) << plan.error().message;
  const pickplace::Run run = simulate(*plan);
  EXPECT_FALSE(run.ok());
  EXPECT_TRUE(hasEvent(run, SimEvent::Kind::Violation, "the TCP is inside 'box1'"));
}

TEST(Plan, ExplicitProgram) {
  const TaskFile task = parse(kCube + R"(
poses:
  above: {xyz: [170, 0, 50]}
  drop: {xyz: [0, 170, 60]}
program:
  - movej: above
  - movel: {xyz: [170, 0, 0]}
    speed: 50
  - grip: cube
  - movel: above
  - movej: drop
    profile: quintic
  - movel: {xyz: [0, 170, 0]}
  - release
  - wait: 0.25
  - movel: drop
  - movej: home
)");
  const Plan plan = planOk(task);
  ASSERT_EQ(plan.stages.size(), 10u);
  EXPECT_EQ(plan.stages[7].kind, StageKind::Wait);
  EXPECT_NEAR(plan.stages[7].duration(), 0.25, 1e-12);
  EXPECT_EQ(plan.stages[1].context, "step 2 (movel)");
  // 50 mm at 50 mm/s takes longer than 1 s.
  EXPECT_GT(plan.stages[1].duration(), 1.0);
  expectWithinLimits(plan);
  const pickplace::Run run = simulate(plan);
  EXPECT_TRUE(run.ok());
  EXPECT_EQ(objectNamed(run, "cube").resting_on, "table");
}

TEST(Plan, GripWithNothingThereFailsTheRun) {
  const TaskFile task = parse(kCube + R"(
program:
  - movej: {xyz: [150, 50, 30]}
  - grip
  - movej: home
)");
  const Plan plan = planOk(task);
  const pickplace::Run run = simulate(plan);
  EXPECT_FALSE(run.ok());
  ASSERT_EQ(run.violations.size(), 1u);
  EXPECT_NE(run.violations[0].message.find("the gripper closes on nothing: the nearest object, "
                                           "'cube', is"),
            std::string::npos)
      << run.violations[0].message;
  EXPECT_NE(run.violations[0].message.find("step 2 (grip)"), std::string::npos);
}

TEST(Plan, ReleaseInMidAirWarns) {
  const TaskFile task = parse(kCube + R"(
program:
  - movej: {xyz: [170, 0, 40]}
  - movel: {xyz: [170, 0, 0]}
  - grip: cube
  - movel: {xyz: [170, 0, 40]}
  - release
  - movej: home
)");
  const pickplace::Run run = simulate(planOk(task));
  EXPECT_TRUE(run.ok());
  EXPECT_EQ(run.warnings, 1);
  EXPECT_TRUE(hasEvent(run, SimEvent::Kind::Warning,
                       "'cube' is released unsupported: its "
                       "bottom is 40.0 mm above the surface"));
  EXPECT_EQ(objectNamed(run, "cube").resting_on, "");
}

TEST(Plan, ExplicitUnreachableMoveNamesTheStep) {
  const std::string message = planError(kCube + R"(
program:
  - movej: {xyz: [170, 0, 50]}
  - movel: {xyz: [170, 0, 400]}
)");
  EXPECT_NE(message.find("step 2 (movel), stage 'movel the pose at (170, 0, 400) mm'"),
            std::string::npos)
      << message;
}

TEST(Plan, CsvHasTheTrajectoryColumnsThenTcpGripperAndStage) {
  auto task = defaultTask();
  ASSERT_TRUE(task);
  const Plan plan = planOk(*task);
  auto csv = planToCsv(plan);
  ASSERT_TRUE(csv) << csv.error().message;
  const std::string header = csv->substr(0, csv->find('\n'));
  EXPECT_EQ(header,
            "t,q1,q2,q3,q4,q5,q6,qd1,qd2,qd3,qd4,qd5,qd6,qdd1,qdd2,qdd3,qdd4,qdd5,qdd6,tcp_x,"
            "tcp_y,tcp_z,tcp_qw,tcp_qx,tcp_qy,tcp_qz,gripper,stage");  // issue 18: one layout
  EXPECT_EQ(static_cast<size_t>(std::count(csv->begin(), csv->end(), '\n')),
            plan.sample_times.size() + 1);
}

}  // namespace
}  // namespace pickplace
