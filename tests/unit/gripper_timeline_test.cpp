// The gripper timeline: the attach rule on hand-made TCP poses (tolerances, names, the state
// it carries from event to event, the gripper fraction over time), and its three users agreeing
// on planned programs: the planner's table check, the simulator's events and violations, and
// the plan JSON the studio page plays back.
#include "pickplace/program/gripper_timeline.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/formats/json.hpp"
#include "pickplace/formats/plan_json.hpp"
#include "pickplace/formats/task_file.hpp"
#include "pickplace/program/planner.hpp"
#include "pickplace/sim/simulator.hpp"
#include "plan_helpers.hpp"

namespace pickplace {
namespace {

/// A TCP or grasp pose at (x, y, z) [m] with z pointing down (the tool above a table).
Pose down(double x, double y, double z) {
  Pose X = rotX(kPi);
  X.translation() = Vector3(x, y, z);
  return X;
}

ObjectSpec object(const std::string& name, const Pose& X_WG) {
  ObjectSpec o;
  o.name = name;
  o.X_WG = X_WG;
  return o;
}

GripperEvent event(GripperEvent::Kind kind, double start, double end, std::string named = {}) {
  GripperEvent e;
  e.kind = kind;
  e.start_s = start;
  e.end_s = end;
  e.object = std::move(named);
  return e;
}
constexpr auto kClose = GripperEvent::Kind::Close;
constexpr auto kOpen = GripperEvent::Kind::Open;

double poseError(const Pose& a, const Pose& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

CheckSettings checks2mm() {
  CheckSettings checks;
  checks.attach_distance = 0.002;
  checks.attach_angle = 5 * kDegToRad;
  return checks;
}

TEST(GripperTimeline, NamedObjectAttachesWithinTheDistanceOnly) {
  const std::vector<ObjectSpec> objects = {object("cube", down(0.17, 0, 0))};
  const std::vector<GripperEvent> close = {event(kClose, 1, 1.5, "cube")};
  const GripperTimeline near =
      gripperTimeline(close, {down(0.17, 0.0015, 0)}, objects, checks2mm());
  ASSERT_EQ(near.actions.size(), 1u);
  const GripperAction& a = near.actions[0];
  EXPECT_EQ(a.outcome, GripOutcome::Attached);
  EXPECT_EQ(a.object, 0);
  EXPECT_EQ(a.held, 0);
  EXPECT_NEAR(a.distance, 0.0015, 1e-15);
  EXPECT_TRUE(a.why.empty());
  // The grasp keeps the object where it was: X_WT * X_TO is its pose at the grip.
  EXPECT_LT(poseError(a.X_WT * a.X_TO, objects[0].X_WG), 1e-15);
  EXPECT_LT(poseError(a.X_WG, objects[0].X_WG), 1e-15);

  const GripperTimeline far = gripperTimeline(close, {down(0.17, 0.003, 0)}, objects, checks2mm());
  const GripperAction& b = far.actions[0];
  EXPECT_EQ(b.outcome, GripOutcome::OutOfTolerance);
  EXPECT_EQ(b.object, 0);
  EXPECT_EQ(b.held, -1);
  EXPECT_NEAR(b.distance, 0.003, 1e-15);
  EXPECT_EQ(b.why,
            "the gripper closes on nothing: 'cube' is 3.0 mm from the TCP and turned 0.0 deg "
            "from it (tolerance 2.0 mm, 5.0 deg)");
}

TEST(GripperTimeline, NamedObjectAttachesWithinTheAngleOnly) {
  const std::vector<ObjectSpec> objects = {object("cube", down(0.17, 0, 0))};
  const std::vector<GripperEvent> close = {event(kClose, 1, 1.5, "cube")};
  for (const double degrees : {4.0, 6.0}) {
    const Pose X_WT = down(0.17, 0, 0) * rotX(degrees * kDegToRad);
    const GripperAction a = gripperTimeline(close, {X_WT}, objects, checks2mm()).actions[0];
    EXPECT_EQ(a.attaches(), degrees < 5) << degrees;
    EXPECT_NEAR(a.angle, degrees * kDegToRad, 1e-12);
    if (!a.attaches()) {
      EXPECT_NE(a.why.find("turned 6.0 deg from it (tolerance 2.0 mm, 5.0 deg)"), std::string::npos)
          << a.why;
    }
  }
}

TEST(GripperTimeline, NamedGripIgnoresOtherObjectsAtTheTcp) {
  // The grip names the ball, 40 mm away; the cube under the TCP is not taken instead.
  const std::vector<ObjectSpec> objects = {object("cube", down(0.17, 0, 0)),
                                           object("ball", down(0.17, 0.04, 0))};
  const GripperAction a =
      gripperTimeline({event(kClose, 0, 0.5, "ball")}, {down(0.17, 0, 0)}, objects, checks2mm())
          .actions[0];
  EXPECT_EQ(a.outcome, GripOutcome::OutOfTolerance);
  EXPECT_EQ(a.object, 1);
  EXPECT_EQ(a.held, -1);
  // An unknown name attaches nothing either and says which object is nearest.
  const GripperAction b =
      gripperTimeline({event(kClose, 0, 0.5, "plate")}, {down(0.17, 0, 0)}, objects, checks2mm())
          .actions[0];
  EXPECT_EQ(b.outcome, GripOutcome::NothingInReach);
  EXPECT_EQ(b.why,
            "the gripper closes on nothing: the nearest object, 'cube', is 0.0 mm from "
            "the TCP");
}

TEST(GripperTimeline, UnnamedGripTakesTheNearestWithinTolerance) {
  const std::vector<ObjectSpec> objects = {object("cube", down(0.17, 0, 0)),
                                           object("ball", down(0.17, 0.0025, 0))};
  const std::vector<GripperEvent> close = {event(kClose, 0, 0.5)};
  // 1.5 mm from the cube, 1 mm from the ball: the ball.
  EXPECT_EQ(gripperTimeline(close, {down(0.17, 0.0015, 0)}, objects, checks2mm()).actions[0].held,
            1);
  EXPECT_EQ(gripperTimeline(close, {down(0.17, 0.0005, 0)}, objects, checks2mm()).actions[0].held,
            0);
  const GripperAction none =
      gripperTimeline(close, {down(0.17, -0.04, 0)}, objects, checks2mm()).actions[0];
  EXPECT_EQ(none.outcome, GripOutcome::NothingInReach);
  EXPECT_EQ(none.object, 0);
  EXPECT_EQ(none.why,
            "the gripper closes on nothing: the nearest object, 'cube', is 40.0 mm "
            "from the TCP");
  const GripperAction empty =
      gripperTimeline(close, {down(0.17, 0, 0)}, {}, checks2mm()).actions[0];
  EXPECT_EQ(empty.outcome, GripOutcome::NoObjects);
  EXPECT_EQ(empty.object, -1);
  EXPECT_TRUE(std::isnan(empty.distance));
  EXPECT_EQ(empty.why, "the gripper closes on nothing: there are no objects");
}

TEST(GripperTimeline, CarriesTheHeldObjectFromEventToEvent) {
  const std::vector<ObjectSpec> objects = {object("cube", down(0.17, 0, 0))};
  const Pose pick = down(0.17, 0.001, 0);
  const Pose place = down(0, 0.17, 0.01) * rotZ(0.3);
  const std::vector<GripperEvent> events = {
      event(kClose, 1, 1.5, "cube"), event(kClose, 2, 2.5),  // grips again while holding
      event(kOpen, 4, 4.5),          event(kOpen, 5, 5.5),   // opens twice
      event(kClose, 6, 6.5),                                 // at the pick: the cube has left
      event(kClose, 7, 7.5, "cube"),                         // at the place: it is there
  };
  const GripperTimeline timeline =
      gripperTimeline(events, {pick, pick, place, place, pick, place}, objects, checks2mm());
  const auto& a = timeline.actions;
  ASSERT_EQ(a.size(), events.size());
  EXPECT_EQ(a[0].outcome, GripOutcome::Attached);
  EXPECT_EQ(a[1].outcome, GripOutcome::AlreadyHolding);
  EXPECT_EQ(a[1].why, "the gripper closes again while holding 'cube'");
  EXPECT_EQ(a[1].held, 0);
  EXPECT_LT(poseError(a[1].X_TO, a[0].X_TO), 1e-15);
  EXPECT_EQ(a[2].outcome, GripOutcome::Released);
  EXPECT_EQ(a[2].held, -1);
  EXPECT_LT(poseError(a[2].X_WG, place * a[0].X_TO), 1e-15);
  EXPECT_EQ(a[3].outcome, GripOutcome::NothingHeld);
  EXPECT_EQ(a[3].why, "the gripper opens with nothing held");
  EXPECT_EQ(a[4].outcome, GripOutcome::NothingInReach);
  EXPECT_EQ(a[5].outcome, GripOutcome::Attached);
  EXPECT_NEAR(a[5].distance, 0.001, 1e-12);
  EXPECT_LT(poseError(a[5].X_WG, a[2].X_WG), 1e-15);
}

TEST(GripperTimeline, ClosedFractionAndHeldObjectOverTime) {
  const std::vector<ObjectSpec> objects = {object("cube", down(0.17, 0, 0))};
  const Pose pick = down(0.17, 0, 0);
  const GripperTimeline timeline =
      gripperTimeline({event(kClose, 1, 1.5), event(kOpen, 3, 3.5), event(kClose, 5, 5)},
                      {pick, pick, down(0, 0.17, 0)}, objects, checks2mm());
  const std::vector<std::array<double, 3>> expected = {
      // t, closed, held
      {0, 0, -1},   {1, 0, -1}, {1.25, 0.5, -1},   {1.5 - 1e-9, 1 - 2e-9, -1},
      {1.5, 1, 0},  {2, 1, 0},  {3.25, 0.5, 0},    {3.5 - 1e-9, 2e-9, 0},
      {3.5, 0, -1}, {4, 0, -1}, {5 - 1e-9, 0, -1},  // a close of zero duration
      {5, 1, -1},   {9, 1, -1},
  };
  for (const auto& [t, closed, held] : expected) {
    EXPECT_NEAR(timeline.closedAt(t), closed, 1e-12) << "t = " << t;
    EXPECT_EQ(timeline.heldAt(t), static_cast<int>(held)) << "t = " << t;
  }
  EXPECT_LT(poseError(timeline.graspAt(2), timeline.actions[0].X_TO), 1e-15);
  EXPECT_LT(poseError(timeline.graspAt(4), Pose::Identity()), 1e-15);
  EXPECT_EQ(timeline.lastDoneAt(0.5), -1);
  EXPECT_EQ(timeline.lastDoneAt(5), 2);
}

// ---- The three users on planned programs ------------------------------------------------

using test::parse;
using test::planOk;

/// The cube picked `offset_mm` beside its grasp frame (attach_distance 2 mm), carried to the
/// place and released with its bottom `place_z_mm` - 20 mm above the table's -20 mm. Sampled
/// at 10 ms (every stage boundary is a sample still), which keeps the sanitizer build quick.
std::string offsetPick(double offset_mm, double place_z_mm = 0, const char* grip = "cube") {
  return fmt::format(R"(
objects:
  - {{name: cube, size: [20, 20, 20], at: {{xyz: [170, 0, 0]}}}}
  - {{name: ball, size: [20, 20, 20], at: {{xyz: [100, -100, 0]}}}}
table: {{z: -20}}
checks: {{attach_distance: 2}}
motion: {{dt: 0.01}}
program:
  - movej: {{xyz: [170, {0}, 40]}}
  - movel: {{xyz: [170, {0}, 0]}}
  - grip: {2}
  - movel: {{xyz: [170, {0}, 40]}}
  - movej: {{xyz: [0, 170, 40]}}
  - movel: {{xyz: [0, 170, {1}]}}
  - release
  - movel: {{xyz: [0, 170, 40]}}
  - movej: home
)",
                     offset_mm, place_z_mm, grip);
}

/// The simulator and the plan JSON say what the timeline says, at every step.
void expectAgreement(const Plan& plan, const pickplace::Run& run) {
  const GripperTimeline& timeline = plan.gripper_timeline;
  ASSERT_EQ(timeline.actions.size(), plan.events.size());
  ASSERT_FALSE(run.samples.empty());
  for (const RunSample& s : run.samples) {
    ASSERT_EQ(s.held, timeline.heldAt(s.t)) << "t = " << s.t;
    ASSERT_EQ(s.gripper, timeline.closedAt(s.t)) << "t = " << s.t;
  }
  const PlanSamples samples(plan);
  for (size_t k = 0; k < samples.size(); ++k) {
    ASSERT_EQ(samples.gripper(k), timeline.closedAt(samples.time(k))) << k;
  }
  // The plan JSON, as the CLI writes it and as the studio sends it to the page.
  for (const nlohmann::json& report :
       {planToJson(plan), nlohmann::json::parse(planToJsonText(plan, {.max_samples = 100}))}) {
    const nlohmann::json& entries = report.at("gripper_timeline");
    ASSERT_EQ(entries.size(), timeline.actions.size());
    for (size_t i = 0; i < entries.size(); ++i) {
      const GripperAction& a = timeline.actions[i];
      const nlohmann::json& e = entries[i];
      EXPECT_EQ(e.at("outcome"), std::string(gripOutcomeName(a.outcome)));
      EXPECT_EQ(e.at("start_s").get<double>(), a.event.start_s);
      EXPECT_EQ(e.at("end_s").get<double>(), a.event.end_s);
      const auto name = [&](int j) {
        return j < 0 ? nlohmann::json(nullptr)
                     : nlohmann::json(plan.task.objects[static_cast<size_t>(j)].name);
      };
      EXPECT_EQ(e.at("attached"), a.attaches() ? name(a.object) : nullptr);
      EXPECT_EQ(e.at("released"), a.releases() ? name(a.object) : nullptr);
      EXPECT_EQ(e.at("held"), name(a.held));
      EXPECT_EQ(e.at("reason"), a.why.empty() ? nlohmann::json(nullptr) : nlohmann::json(a.why));
      if (a.held >= 0) {
        EXPECT_EQ(e.at("grasp").at("matrix"), matrixJson(a.X_TO));
      } else {
        EXPECT_TRUE(e.at("grasp").is_null());
      }
    }
  }
}

TEST(GripperTimeline, PickOneAndAHalfMillimetresOffAttaches) {
  const Plan plan = planOk(parse(offsetPick(1.5)));
  const GripperTimeline& timeline = plan.gripper_timeline;
  ASSERT_EQ(timeline.actions.size(), 2u);
  const GripperAction& grip = timeline.actions[0];
  const GripperAction& release = timeline.actions[1];
  EXPECT_EQ(grip.outcome, GripOutcome::Attached);
  EXPECT_NEAR(grip.distance, 0.0015, 1e-9);
  EXPECT_NEAR(grip.X_TO.translation().norm(), 0.0015, 1e-9);
  EXPECT_EQ(release.outcome, GripOutcome::Released);
  // The cube keeps its offset in the tool: it lands 1.5 mm beside the place, on the table.
  EXPECT_NEAR((release.X_WG.translation() - Vector3(0, 0.17, 0)).norm(), 0.0015, 1e-9);

  const pickplace::Run run = simulate(plan);
  EXPECT_TRUE(run.ok());
  int attaches = 0;
  for (const SimEvent& e : run.events) {
    if (e.kind != SimEvent::Kind::Attach) continue;
    ++attaches;
    EXPECT_EQ(e.message, "'cube' attached to the tool (1.5 mm from the TCP)");
    EXPECT_EQ(e.t, grip.event.end_s);
  }
  EXPECT_EQ(attaches, 1);
  const ObjectResult& cube = run.objects[0];
  EXPECT_EQ(cube.resting_on, "table");
  EXPECT_EQ(poseError(cube.final_pose, release.X_WG), 0);
  expectAgreement(plan, run);
  EXPECT_EQ(planToJson(plan)["gripper_timeline"][0]["attached"], "cube");
}

TEST(GripperTimeline, PickThreeMillimetresOffAttachesNothingForEveryone) {
  const Plan plan = planOk(parse(offsetPick(3)));
  const GripperAction& grip = plan.gripper_timeline.actions[0];
  EXPECT_EQ(grip.outcome, GripOutcome::OutOfTolerance);
  EXPECT_EQ(grip.held, -1);
  EXPECT_EQ(plan.gripper_timeline.actions[1].outcome, GripOutcome::NothingHeld);

  const pickplace::Run run = simulate(plan);
  ASSERT_EQ(run.violations.size(), 1u);
  const SimEvent& violation = run.violations[0];
  EXPECT_EQ(violation.message, "step 3 (grip), stage 'grip cube': " + grip.why);
  EXPECT_NE(violation.message.find("'cube' is 3.0 mm from the TCP"), std::string::npos);
  EXPECT_EQ(violation.object, "cube");
  EXPECT_EQ(violation.t, grip.event.end_s);
  EXPECT_EQ(poseError(run.objects[0].final_pose, run.objects[0].initial_pose), 0);
  expectAgreement(plan, run);
  const nlohmann::json entry = planToJson(plan)["gripper_timeline"][0];
  EXPECT_TRUE(entry["attached"].is_null());
  EXPECT_EQ(entry["concerns"], "cube");
  EXPECT_NEAR(entry["distance_m"].get<double>(), 0.003, 1e-9);
}

TEST(GripperTimeline, GripWithNothingThereAgrees) {
  // The default tolerances; the gripper closes 40 mm above the cube.
  const Plan plan = planOk(parse(R"(
objects:
  - {name: cube, size: [20, 20, 20], at: {xyz: [170, 0, 0]}}
motion: {dt: 0.01}
program:
  - movej: {xyz: [170, 0, 40]}
  - grip
  - release
  - movej: home
)"));
  const GripperAction& grip = plan.gripper_timeline.actions[0];
  EXPECT_EQ(grip.outcome, GripOutcome::NothingInReach);
  const pickplace::Run run = simulate(plan);
  ASSERT_EQ(run.violations.size(), 1u);
  EXPECT_EQ(run.violations[0].message,
            "step 2 (grip), stage 'grip': the gripper closes on nothing: the nearest object, "
            "'cube', is 40.0 mm from the TCP");
  EXPECT_EQ(run.violations[0].object, "");
  expectAgreement(plan, run);
  const nlohmann::json entry = planToJson(plan)["gripper_timeline"][0];
  EXPECT_TRUE(entry["attached"].is_null());
  EXPECT_TRUE(entry["held"].is_null());
  EXPECT_EQ(entry["reason"], grip.why);
}

TEST(GripperTimeline, PlannerChecksTheTableWithWhatTheTimelineHolds) {
  // Placed 10 mm low: the held cube's bottom would go 10 mm into the table, the TCP not.
  const auto held = planProgram(parse(offsetPick(1.5, -10)));
  ASSERT_FALSE(held);
  EXPECT_EQ(held.error().kind, ErrorKind::Collision);
  EXPECT_EQ(held.error().location.stage, 5);
  EXPECT_NE(held.error().message.find("the held object 'cube' goes 10.0 mm below the table top"),
            std::string::npos)
      << held.error().message;
  // Nothing held, nothing below the table: 3 mm off, or the grip names the ball 100 mm away
  // while the TCP is 1.5 mm from the cube (the named object or nothing).
  for (const std::string& text : {offsetPick(3, -10), offsetPick(1.5, -10, "ball")}) {
    const Plan plan = planOk(parse(text));
    EXPECT_EQ(plan.gripper_timeline.actions[0].held, -1);
    const pickplace::Run run = simulate(plan);
    ASSERT_FALSE(run.violations.empty());
    EXPECT_NE(run.violations[0].message.find("the gripper closes on nothing"), std::string::npos);
    for (const SimEvent& v : run.violations) {
      EXPECT_EQ(v.message.find("held object"), std::string::npos) << v.message;
    }
    expectAgreement(plan, run);
  }
}

}  // namespace
}  // namespace pickplace
