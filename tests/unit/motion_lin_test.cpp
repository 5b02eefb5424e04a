// Straight-line Cartesian moves (LIN).
#include <gtest/gtest.h>

#include <random>

#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/motion/cartesian_move.hpp"
#include "test_helpers.hpp"

namespace pickplace {
namespace {

// The report's pick pose: (170, 0, 0) mm, tool z straight down.
Pose pickPose() {
  return poseFromXyzRpy(Vector3(0.17, 0, 0), Rpy{kPi, 0, 0});
}

struct LineCheck {
  double max_off_line = 0;     // m
  double max_orientation = 0;  // rad, against an independent SLERP
  double max_speed = 0;        // m/s, TCP
  double max_joint_velocity_ratio = 0;
  double max_joint_acceleration_ratio = 0;
  double max_step = 0;  // rad between consecutive 0.1 ms samples
};

// Samples every 0.1 ms: the planner's 1 ms knots and ten points between each two of them.
LineCheck checkLine(const RobotModel& model, const CartesianMove& m) {
  LineCheck c;
  const Vector3 p0 = m.from().translation(), p1 = m.to().translation();
  Quaternion q0(m.from().linear()), q1(m.to().linear());
  const double dt = 0.1e-3;
  JointVector prev = m.start();
  Vector3 prev_p = p0;
  for (double t = 0; t <= m.duration() + 1e-12; t += dt) {
    const JointState s = m.at(t);
    const Pose X = forwardKinematics(model, s.q);
    const Vector3 p = X.translation();
    // Distance from the segment p0-p1.
    const Vector3 d = p1 - p0;
    const double len2 = d.squaredNorm();
    const double u = len2 > 0 ? std::clamp((p - p0).dot(d) / len2, 0.0, 1.0) : 0.0;
    c.max_off_line = std::max(c.max_off_line, (p - (p0 + u * d)).norm());
    const double sigma = m.pathAt(t).position;
    const Quaternion expected = q0.slerp(sigma, q1);
    c.max_orientation =
        std::max(c.max_orientation, rotationAngleBetween(X.linear(), expected.toRotationMatrix()));
    if (t > 0) c.max_speed = std::max(c.max_speed, (p - prev_p).norm() / dt);
    for (int i = 0; i < kDof; ++i) {
      c.max_joint_velocity_ratio =
          std::max(c.max_joint_velocity_ratio, std::abs(s.qd[i]) / model.limits(i).max_velocity);
      c.max_joint_acceleration_ratio = std::max(
          c.max_joint_acceleration_ratio, std::abs(s.qdd[i]) / model.limits(i).max_acceleration);
    }
    c.max_step = std::max(c.max_step, (s.q - prev).cwiseAbs().maxCoeff());
    prev = s.q;
    prev_p = p;
  }
  return c;
}

CartesianMoveRequest request(const RobotModel& model, const IkSolver& ik, const Pose& from,
                             const Pose& to, const JointVector& near) {
  CartesianMoveRequest r;
  r.from = from;
  r.to = to;
  r.start = ik.solveNearest(from, near)->q;
  (void)model;
  return r;
}

TEST(Lin, ApproachPoseIsBackAlongToolZ) {
  const Pose X = pickPose();
  const Pose up = approachPose(X, 0.05);
  EXPECT_NEAR((up.translation() - Vector3(0.17, 0, 0.05)).norm(), 0, 1e-15);  // tool z is down
  EXPECT_TRUE(up.linear().isApprox(X.linear()));
  EXPECT_TRUE(departPose(X, 0.05).isApprox(up));
}

TEST(Lin, ApproachStaysOnTheLineWithinTheLimits) {
  const RobotModel model = test::robot("seed6r");
  const IkSolver ik(model);
  for (ProfileType profile : {ProfileType::Lspb, ProfileType::SCurve}) {
    CartesianMoveRequest r =
        request(model, ik, approachPose(pickPose(), 0.1), pickPose(), model.home());
    r.profile = profile;
    auto m = planCartesianMove(model, ik, r);
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_NEAR(m->length(), 0.1, 1e-12);
    const LineCheck c = checkLine(model, *m);
    EXPECT_LT(c.max_off_line, 1e-6);
    EXPECT_LT(c.max_orientation, 1e-6);
    EXPECT_LE(c.max_speed, r.limits.speed * (1 + 1e-3));
    EXPECT_GT(c.max_speed, r.limits.speed * 0.95);  // it does reach the requested speed
    EXPECT_LE(c.max_joint_velocity_ratio, 1 + 1e-9);
    EXPECT_LE(c.max_joint_acceleration_ratio, 1 + 1e-9);
    EXPECT_EQ(m->at(0).q, r.start);
    const Pose end = forwardKinematics(model, m->at(m->duration()).q);
    EXPECT_LT((end.translation() - pickPose().translation()).norm(), 1e-9);
    // The IK ran at every 1 ms of the line (at least).
    EXPECT_GE(m->ikSolves(), static_cast<int>(0.9 * m->duration() / 1e-3));
    EXPECT_FALSE(m->timeScaled());
  }
}

TEST(Lin, OrientationFollowsTheSlerpOnTheSameParameter) {
  const RobotModel model = test::robot("seed6r");
  const IkSolver ik(model);
  std::mt19937_64 rng(5);
  int planned = 0;
  for (int c = 0; c < test::caseCount(200); ++c) {
    const JointVector qa = test::randomConfiguration(model, rng, 2.0);
    JointVector qb = qa;
    std::uniform_real_distribution<double> d(-0.25, 0.25);
    for (int i = 0; i < kDof; ++i) qb[i] += d(rng);
    CartesianMoveRequest r;
    r.from = forwardKinematics(model, qa);
    r.to = forwardKinematics(model, qb);
    r.start = qa;
    r.profile = c % 2 ? ProfileType::SCurve : ProfileType::Lspb;
    CartesianFailure why;
    auto m = planCartesianMove(model, ik, r, &why);
    if (!m) {  // random lines may leave the workspace or cross a singularity: then say where
      EXPECT_GE(why.distance, 0);
      EXPECT_LE(why.distance, (r.to.translation() - r.from.translation()).norm() + 1e-9);
      EXPECT_FALSE(why.reason.empty());
      EXPECT_NE(m.error().message.find("mm along the line"), std::string::npos);
      continue;
    }
    ++planned;
    const LineCheck lc = checkLine(model, *m);
    EXPECT_LT(lc.max_off_line, 1e-6) << "case " << c;
    EXPECT_LT(lc.max_orientation, 1e-6) << "case " << c;
    EXPECT_LE(lc.max_speed, r.limits.speed * (1 + 1e-3)) << "case " << c;
    // Within the limits between the planner's knots too (its final check, docs/motion.md).
    EXPECT_LE(lc.max_joint_velocity_ratio, 1 + 1e-9) << "case " << c;
    EXPECT_LE(lc.max_joint_acceleration_ratio, 1 + 1e-9) << "case " << c;
    EXPECT_LT(lc.max_step, 0.05) << "case " << c;  // no branch switch, no 2 pi jump
    const Pose end = forwardKinematics(model, m->end());
    EXPECT_LT((end.translation() - r.to.translation()).norm(), 1e-9);
    EXPECT_LT(rotationAngleBetween(end.linear(), r.to.linear()), 1e-9);
  }
  EXPECT_GT(planned, test::caseCount(200) / 2);
}

TEST(Lin, OutOfReachFailsAndSaysWhere) {
  const RobotModel model = test::robot("seed6r");
  const IkSolver ik(model);
  const Pose from = approachPose(pickPose(), 0.05);
  Pose to = from;
  to.translation().x() = 0.5;  // far beyond the 232 mm reach at this height
  CartesianMoveRequest r = request(model, ik, from, to, model.home());
  CartesianFailure why;
  auto m = planCartesianMove(model, ik, r, &why);
  ASSERT_FALSE(m);
  EXPECT_NE(why.reason.find("reach"), std::string::npos) << why.reason;
  EXPECT_GT(why.distance, 0.0);
  EXPECT_LT(why.distance, 0.33);
  // Just before the reported point the pose is reachable, just after it is not.
  Pose before = from, after = from;
  before.translation().x() += why.distance - 1e-4;
  after.translation().x() += why.distance + 1e-4;
  EXPECT_TRUE(ik.solveNearest(before, r.start));
  EXPECT_FALSE(ik.solveNearest(after, r.start));
}

TEST(Lin, AcrossTheWristSingularity) {
  // seed6r's axes 4 and 6 align at q5 = -pi/2 (theta5 = 0).
  const RobotModel model = test::robot("seed6r");
  const IkSolver ik(model);
  JointVector qs;
  qs << 0.2, 0.25, 2.2, 0.0, -kPi / 2, 0.0;  // elbow well bent, wrist singular
  EXPECT_LT(manipulability(model, qs), 1e-9);
  // A line whose midpoint is exactly singular: from one side of it to the other. The joints
  // go through it continuously (joint 5 through -90 deg, joints 4 and 6 at 0) while the
  // wrist label flips: planned, the end on the other wrist, a warning saying where.
  JointVector qa = qs, qb = qs;
  qa[4] += 0.3;
  qb[4] -= 0.3;
  CartesianMoveRequest r;
  r.from = forwardKinematics(model, qa);
  r.to = forwardKinematics(model, qb);
  r.start = qa;
  CartesianFailure why;
  auto through = planCartesianMove(model, ik, r, &why);
  ASSERT_TRUE(through) << through.error().message;
  const LineCheck t = checkLine(model, *through);
  EXPECT_LT(t.max_off_line, 1e-6);
  EXPECT_LT(t.max_orientation, 1e-6);
  EXPECT_LE(t.max_joint_velocity_ratio, 1 + 1e-9);
  EXPECT_LE(t.max_joint_acceleration_ratio, 1 + 1e-9);
  EXPECT_LT(t.max_step, 0.05);  // no jump
  EXPECT_LT((through->end() - qb).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(through->branch().wrist, Wrist::NoFlip);
  EXPECT_EQ(through->endBranch().wrist, Wrist::Flip);
  EXPECT_EQ(through->endBranch().elbow, through->branch().elbow);
  ASSERT_EQ(through->warnings().size(), 1u);
  const std::string& flip = through->warnings()[0];
  EXPECT_NE(flip.find("wrist singularity at "), std::string::npos) << flip;
  const double at_mm = std::stod(flip.substr(flip.find(" at ") + 4));
  EXPECT_GT(at_mm, 0.3 * through->length() * 1e3) << flip;
  EXPECT_LT(at_mm, 0.7 * through->length() * 1e3) << flip;
  // Missing the singular pose (joint 4 at the goal 1e-4 rad off): joints 4 and 6 would have
  // to swing half a turn within a hair of the line, faster than any re-timing allows:
  // refused, saying where.
  qb[3] = 1e-4;
  r.to = forwardKinematics(model, qb);
  auto miss = planCartesianMove(model, ik, r, &why);
  ASSERT_FALSE(miss);
  EXPECT_NE(why.reason.find("too close to a singularity"), std::string::npos) << why.reason;
  EXPECT_GT(why.fraction, 0.3);
  EXPECT_LT(why.fraction, 0.7);
  EXPECT_NE(miss.error().message.find("mm along the line"), std::string::npos);
  // Missing it by more (0.01 rad): the half turn is slow enough to follow, re-timed.
  qb[3] = 0.01;
  r.to = forwardKinematics(model, qb);
  auto swing = planCartesianMove(model, ik, r, &why);
  ASSERT_TRUE(swing) << swing.error().message;
  EXPECT_TRUE(swing->timeScaled());
  const LineCheck sw = checkLine(model, *swing);
  EXPECT_LT(sw.max_off_line, 1e-6);
  EXPECT_LT(sw.max_step, 0.05);
  EXPECT_GT(std::abs(swing->end()[3] - swing->start()[3]), 3.0);  // the half turn
  EXPECT_LE(sw.max_joint_velocity_ratio, 1 + 1e-9);
  qb[3] = 0;
  // Passing near it (not through): the line slows down instead of failing.
  qa = qs, qb = qs;
  qa[4] += 0.03;
  qb[4] += 0.03;
  qa[3] = -0.4;
  qb[3] = 0.4;
  r.from = forwardKinematics(model, qa);
  r.to = forwardKinematics(model, qb);
  r.start = qa;
  r.limits.rotation_speed = 20.0;
  r.limits.rotation_acceleration = 200.0;
  auto near = planCartesianMove(model, ik, r, &why);
  ASSERT_TRUE(near) << near.error().message;
  EXPECT_TRUE(near->timeScaled());
  const LineCheck c = checkLine(model, *near);
  EXPECT_LT(c.max_off_line, 1e-6);
  EXPECT_LE(c.max_joint_velocity_ratio, 1 + 1e-9);
  EXPECT_LE(c.max_joint_acceleration_ratio, 1 + 1e-9);
  EXPECT_LT(c.max_step, 0.05);
}

TEST(Lin, SlowsDownWhereTheJointsWouldExceedTheirLimits) {
  // Close to axis 1 a fast horizontal line needs a high joint 1 speed.
  const RobotModel model = test::robot("seed6r");
  const IkSolver ik(model);
  const Pose from = poseFromXyzRpy(Vector3(0.12, -0.1, 0.05), Rpy{kPi, 0, 0});
  const Pose to = poseFromXyzRpy(Vector3(0.12, 0.1, 0.05), Rpy{kPi, 0, 0});
  CartesianMoveRequest r = request(model, ik, from, to, model.home());
  r.limits.speed = 0.5;
  r.limits.acceleration = 5;
  auto m = planCartesianMove(model, ik, r);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_TRUE(m->timeScaled());
  ASSERT_FALSE(m->warnings().empty());
  EXPECT_NE(m->warnings()[0].find("slowed down"), std::string::npos);
  const LineCheck c = checkLine(model, *m);
  EXPECT_LT(c.max_off_line, 1e-6);
  EXPECT_LE(c.max_speed, 0.5 * (1 + 1e-3));
  EXPECT_LE(c.max_joint_velocity_ratio, 1 + 1e-9);
  EXPECT_LE(c.max_joint_acceleration_ratio, 1 + 1e-9);
  EXPECT_GT(c.max_joint_velocity_ratio, 0.95);  // the limiting joint is at its limit
}

TEST(Lin, StaysWithinTheAccelerationLimitBetweenTheKnots) {
  // A re-timed scurve line (case 3091 of 4000 lines drawn as in the random lines above, seed 5)
  // whose path acceleration jumps at the knots: the re-timing holds every joint at the knots,
  // and between them joint limits are exceeded by a hair, so the final check slows the whole
  // line uniformly (by 0.04 %: too little for a warning, which starts at 0.1 %). Before the
  // re-timing on the path grid (issue 13), case 193 needed 0.3 %; it needs none now.
  const RobotModel model = test::robot("seed6r");
  const IkSolver ik(model);
  JointVector qa, qb;
  qa << 0.78233579861477365, 1.1204963088853841, 0.48010430636808588, -1.439646170001053,
      1.2389571953143936, -1.2527007261528449;
  qb << 0.83490148213048543, 1.008592885312162, 0.57465211942326322, -1.3209144996169719,
      1.1020928012943438, -1.197596019699579;
  CartesianMoveRequest r;
  r.from = forwardKinematics(model, qa);
  r.to = forwardKinematics(model, qb);
  r.start = qa;
  r.profile = ProfileType::SCurve;
  auto m = planCartesianMove(model, ik, r);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_TRUE(m->timeScaled());
  EXPECT_GT(m->stretch(), 1.0);
  EXPECT_LT(m->stretch(), 1.001);
  for (const std::string& w : m->warnings())
    EXPECT_EQ(w.find("slowed down uniformly"), std::string::npos) << w;
  // Every 10 us: nothing over any limit, and the stretched law still ends at the goal.
  double worst = 0;
  for (double t = 0; t <= m->duration(); t += 1e-5) {
    const JointState s = m->at(t);
    for (int i = 0; i < kDof; ++i) {
      worst = std::max(worst, std::abs(s.qdd[i]) / model.limits(i).max_acceleration);
      ASSERT_LE(std::abs(s.qd[i]), model.limits(i).max_velocity * (1 + 1e-9)) << t;
    }
  }
  EXPECT_LE(worst, 1.0);
  EXPECT_GT(worst, 0.99);  // the limiting joint is at its limit, not far below it
  const Pose end = forwardKinematics(model, m->at(m->duration()).q);
  EXPECT_LT((end.translation() - r.to.translation()).norm(), 1e-9);
  EXPECT_EQ(m->pathAt(m->duration()).position, 1.0);
  EXPECT_EQ(m->pathAt(m->duration() * 2).velocity, 0.0);
}

TEST(Lin, BadInput) {
  const RobotModel model = test::robot("seed6r");
  const IkSolver ik(model);
  CartesianMoveRequest r =
      request(model, ik, approachPose(pickPose(), 0.05), pickPose(), model.home());
  CartesianMoveRequest bad = r;
  bad.start[0] += 0.1;  // not at `from`
  EXPECT_FALSE(planCartesianMove(model, ik, bad));
  bad = r;
  bad.profile = ProfileType::Cubic;
  EXPECT_FALSE(planCartesianMove(model, ik, bad));
  bad = r;
  bad.limits.speed = 0;
  EXPECT_FALSE(planCartesianMove(model, ik, bad));
  bad = r;
  bad.to.translation().x() = std::nan("");
  EXPECT_FALSE(planCartesianMove(model, ik, bad));
  bad = r;
  bad.to = bad.from;
  auto zero = planCartesianMove(model, ik, bad);
  ASSERT_TRUE(zero);
  EXPECT_EQ(zero->duration(), 0);
}

// Issue 13: the 100 mm vertical line of seed6r (TCP x 170 mm, tool down, z 55 -> -45 mm) as
// `pickplace traj lin --speed 6250 --mm` plans it (start: the IK solution nearest to home). At
// 6.25 m/s the TCP limits never bind once its acceleration is high: the joints do. TOPP-RA
// (C++, 1000 grid points) times the same joint path in 0.5616 s.
TEST(Lin, AJointLimitedLineIsTimeOptimalAtAnyTcpAcceleration) {
  const RobotModel model = test::robot("seed6r");
  const IkSolver ik(model);
  const Pose from = poseFromXyzRpy(Vector3(0.17, 0, 0.055), Rpy{kPi, 0, 0});
  const Pose to = poseFromXyzRpy(Vector3(0.17, 0, -0.045), Rpy{kPi, 0, 0});
  CartesianMoveRequest r = request(model, ik, from, to, model.home());
  r.limits.speed = 6.25;
  double previous = INFINITY;
  for (double acceleration : {1.0, 2.0, 5.0, 20.0, 1e3, 1e6}) {
    r.limits.acceleration = acceleration;
    auto m = planCartesianMove(model, ik, r);
    ASSERT_TRUE(m) << m.error().message;
    // A higher TCP acceleration never makes the line slower.
    EXPECT_LE(m->duration(), previous * (1 + 1e-12)) << acceleration << " m/s^2";
    previous = m->duration();
    const LineCheck c = checkLine(model, *m);
    EXPECT_LT(c.max_off_line, 1e-6) << acceleration;
    EXPECT_LE(c.max_joint_velocity_ratio, 1 + 1e-9) << acceleration;
    EXPECT_LE(c.max_joint_acceleration_ratio, 1 + 1e-9) << acceleration;
    if (acceleration < 2) continue;  // at 1 m/s^2 the TCP acceleration binds (0.6324 s nominal)
    EXPECT_NEAR(m->duration(), 0.5616, 1e-3 * 0.5616) << acceleration << " m/s^2";
    // Which limit binds where: joint 2's or 3's acceleration along the whole line (bang-bang
    // in the joints), never the TCP.
    double joint_acceleration = 0;
    for (const PathBindingSpan& span : m->limitedBy()) {
      if (span.binding.kind == PathBinding::Kind::JointAcceleration) {
        EXPECT_TRUE(span.binding.joint == 1 || span.binding.joint == 2) << span.binding.label();
        joint_acceleration += span.s_to - span.s_from;
      }
      EXPECT_NE(span.binding.kind, PathBinding::Kind::PathAcceleration) << acceleration;
    }
    EXPECT_GT(joint_acceleration, 0.95) << acceleration;
  }
}

}  // namespace
}  // namespace pickplace
