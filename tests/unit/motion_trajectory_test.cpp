// Trajectories: chaining, sampling, CSV and JSON.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/motion/trajectory.hpp"
#include "test_helpers.hpp"

namespace pickplace {
namespace {

JointMove ptp(const RobotModel& model, const JointVector& a, const JointVector& b,
              ProfileType type = ProfileType::Quintic) {
  JointMoveRequest r;
  r.from = a;
  r.to = b;
  r.profile = type;
  return planJointMove(model, r).value();
}

// The report's cycle in miniature: PTP to the point above the pick, LIN down, grip (hold),
// LIN up, PTP away.
Trajectory cycle(const RobotModel& model) {
  const IkSolver ik(model);
  const Pose pick = poseFromXyzRpy(Vector3(0.17, 0, 0), Rpy{kPi, 0, 0});
  const Pose above = approachPose(pick, 0.05);
  const JointVector q_above = ik.solveNearest(above, model.home())->q;
  Trajectory t;
  EXPECT_TRUE(t.append(ptp(model, model.home(), q_above), "to grasp-up"));
  CartesianMoveRequest down;
  down.from = above;
  down.to = pick;
  down.start = q_above;
  const CartesianMove lin_down = planCartesianMove(model, ik, down).value();
  const JointVector q_pick = lin_down.end();
  EXPECT_TRUE(t.append(lin_down, "approach pick"));
  EXPECT_TRUE(t.appendHold(0.5, "grip"));
  CartesianMoveRequest up;
  up.from = pick;
  up.to = above;
  up.start = q_pick;
  EXPECT_TRUE(t.append(planCartesianMove(model, ik, up).value(), "depart pick"));
  EXPECT_TRUE(t.append(ptp(model, t.end(), model.home(), ProfileType::SCurve), "home"));
  return t;
}

TEST(Trajectory, ChainsSegmentsBackToBack) {
  const RobotModel model = test::robot("seed6r");
  const Trajectory t = cycle(model);
  ASSERT_EQ(t.segments().size(), 5u);
  double expected_start = 0;
  for (const Segment& s : t.segments()) {
    EXPECT_DOUBLE_EQ(s.start_time, expected_start);
    expected_start += s.duration;
  }
  EXPECT_DOUBLE_EQ(t.duration(), expected_start);
  EXPECT_EQ(t.segments()[2].kind, SegmentKind::Hold);
  EXPECT_EQ(t.segments()[1].label, "approach pick");
  // Continuous across every boundary.
  for (const Segment& s : t.segments()) {
    const TrajectoryState a = t.at(s.start_time - 1e-9), b = t.at(s.start_time + 1e-9);
    EXPECT_LT((a.joints.q - b.joints.q).cwiseAbs().maxCoeff(), 1e-7);
    EXPECT_LT((a.joints.qd - b.joints.qd).cwiseAbs().maxCoeff(), 1e-5);
  }
  EXPECT_EQ(t.at(-1).joints.q, model.home());
  EXPECT_LT((t.at(t.duration() + 1).joints.q - model.home()).norm(), 1e-12);
  EXPECT_EQ(t.segmentAt(t.segments()[2].start_time + 0.1), 2);
}

TEST(Trajectory, RefusesASegmentThatDoesNotStartWhereTheLastEnds) {
  const RobotModel model = test::robot("seed6r");
  Trajectory t;
  JointVector a = JointVector::Zero(), b = JointVector::Constant(0.3);
  ASSERT_TRUE(t.append(ptp(model, a, b)));
  auto bad = t.append(ptp(model, a, b));
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("joint 1"), std::string::npos);
  Trajectory empty;
  EXPECT_FALSE(empty.appendHold(1.0));
  EXPECT_FALSE(t.appendHold(-1.0));
}

TEST(Trajectory, SamplesIncludeBothEndsAndEndExactly) {
  const RobotModel model = test::robot("seed6r");
  Trajectory t;
  JointMoveRequest r;
  r.to = JointVector::Constant(0.2);
  r.profile = ProfileType::Lspb;
  r.duration = 1.0;
  ASSERT_TRUE(t.append(planJointMove(model, r).value()));
  auto s = sampleTrajectory(model, t, 0.3);  // 0, 0.3, 0.6, 0.9, 1.0
  ASSERT_TRUE(s);
  ASSERT_EQ(s->size(), 5u);
  EXPECT_EQ(s->front().t, 0);
  EXPECT_EQ(s->back().t, 1.0);
  EXPECT_EQ(s->back().q, r.to);
  for (size_t k = 1; k < s->size(); ++k) EXPECT_GT((*s)[k].t, (*s)[k - 1].t);
  auto exact = sampleTrajectory(model, t, 0.25);  // divides: 0, .25, .5, .75, 1
  ASSERT_EQ(exact->size(), 5u);
  auto fine = sampleTrajectory(model, t, 0.001);
  ASSERT_EQ(fine->size(), 1001u);
  EXPECT_TRUE((*fine)[500].X_WT.isApprox(forwardKinematics(model, (*fine)[500].q)));
  EXPECT_FALSE(sampleTrajectory(model, t, 0));
  EXPECT_FALSE(sampleTrajectory(model, t, -1));
  EXPECT_FALSE(sampleTrajectory(model, Trajectory{}, 0.01));
}

TEST(Trajectory, CsvHeaderAndRows) {
  const RobotModel model = test::robot("seed6r");
  const Trajectory t = cycle(model);
  const auto samples = sampleTrajectory(model, t, 0.01).value();
  CsvOptions options;
  options.extra.push_back({"stage", std::vector<std::string>(samples.size(), "x")});
  const std::string csv = samplesToCsv(samples, options).value();
  std::istringstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "t,q1,q2,q3,q4,q5,q6,qd1,qd2,qd3,qd4,qd5,qd6,qdd1,qdd2,qdd3,qdd4,qdd5,qdd6,"
            "tcp_x,tcp_y,tcp_z,tcp_qw,tcp_qx,tcp_qy,tcp_qz,stage");
  std::string line;
  size_t rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 26);
  }
  EXPECT_EQ(rows, samples.size());
  // Values read back exactly.
  std::istringstream first(csv.substr(csv.find('\n') + 1));
  std::getline(first, line);
  std::vector<double> v;
  std::stringstream cells(line);
  std::string cell;
  while (std::getline(cells, cell, ',') && v.size() < 7) v.push_back(std::stod(cell));
  EXPECT_EQ(v[0], 0.0);
  for (int i = 0; i < kDof; ++i) EXPECT_EQ(v[static_cast<size_t>(i + 1)], samples[0].q[i]);
  options.extra[0].values.pop_back();
  EXPECT_FALSE(samplesToCsv(samples, options));
}

TEST(Trajectory, Json) {
  const RobotModel model = test::robot("seed6r");
  const Trajectory t = cycle(model);
  const auto samples = sampleTrajectory(model, t, 0.02).value();
  const auto j = nlohmann::json::parse(samplesToJson(t, samples, 0.02));
  EXPECT_EQ(j["count"].get<size_t>(), samples.size());
  EXPECT_EQ(j["t"].size(), samples.size());
  EXPECT_EQ(j["q"][0].size(), 6u);
  EXPECT_EQ(j["segments"].size(), 5u);
  EXPECT_EQ(j["segments"][1]["kind"], "cartesian");
  EXPECT_EQ(j["units"]["q"], "rad");
  EXPECT_DOUBLE_EQ(j["duration"].get<double>(), t.duration());
  EXPECT_DOUBLE_EQ(j["tcp"]["position"][0][2].get<double>(), samples[0].X_WT.translation().z());
}

}  // namespace
}  // namespace pickplace
