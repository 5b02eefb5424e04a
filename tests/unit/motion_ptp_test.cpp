// Synchronised joint moves (PTP).
#include <gtest/gtest.h>

#include <random>

#include "pickplace/motion/joint_move.hpp"
#include "test_helpers.hpp"

namespace pickplace {
namespace {

constexpr ProfileType kAll[] = {ProfileType::Cubic, ProfileType::Quintic, ProfileType::Lspb,
                                ProfileType::SCurve};

ProfileLimits jointLimits(const RobotModel& model, int i, double s = 1) {
  const JointLimits& l = model.limits(i);
  return {l.max_velocity * s, l.max_acceleration * s * s, l.max_jerk * s * s * s};
}

double ownMinimumTime(ProfileType type, double p0, double p1, const ProfileLimits& l) {
  switch (type) {
    case ProfileType::Cubic:
      return CubicProfile::minimumTime(p0, p1, l)->duration();
    case ProfileType::Quintic:
      return QuinticProfile::minimumTime(p0, p1, l)->duration();
    case ProfileType::Lspb:
      return LspbProfile::minimumTime(p0, p1, l)->duration();
    case ProfileType::SCurve:
      return SCurveProfile::minimumTime(p0, p1, l)->duration();
  }
  return 0;
}

TEST(Ptp, SlowestJointSetsTheDurationOthersKeepTheirShapeAndLimits) {
  const RobotModel model = test::robot("seed6r");
  std::mt19937_64 rng(7);
  const int n = test::caseCount(2000);
  for (int c = 0; c < n; ++c) {
    JointMoveRequest r;
    r.from = test::randomConfiguration(model, rng);
    r.to = test::randomConfiguration(model, rng);
    r.profile = kAll[c % 4];
    r.synchronization = PtpSynchronization::Time;  // phase: motion_state_move_test.cpp
    auto move = planJointMove(model, r);
    ASSERT_TRUE(move) << move.error().message;
    EXPECT_TRUE(move->warnings.empty());
    double slowest = 0;
    for (int i = 0; i < kDof; ++i)
      slowest =
          std::max(slowest, ownMinimumTime(r.profile, r.from[i], r.to[i], jointLimits(model, i)));
    EXPECT_NEAR(move->duration, slowest, 1e-12 * slowest);
    ASSERT_GE(move->leading_joint, 0);
    const JointState s0 = move->at(0), s1 = move->at(move->duration);
    for (int i = 0; i < kDof; ++i) {
      const Profile& p = move->joints[static_cast<size_t>(i)];
      EXPECT_EQ(s0.q[i], r.from[i]);
      EXPECT_EQ(s1.q[i], r.to[i]);
      EXPECT_NEAR(s1.qd[i], 0, 1e-9);
      EXPECT_DOUBLE_EQ(p.duration(), move->duration);
      const ProfilePeaks pk = p.peaks();
      const ProfileLimits l = jointLimits(model, i);
      EXPECT_LE(pk.velocity, l.max_velocity * (1 + 1e-9));
      EXPECT_LE(pk.acceleration, l.max_acceleration * (1 + 1e-9));
      if (r.profile == ProfileType::SCurve || r.profile == ProfileType::Quintic) {
        EXPECT_LE(pk.jerk, l.max_jerk * (1 + 1e-9));
      }
    }
    // The same shape, stretched: joint i at t is its own minimum-time profile at t * Ti / T.
    if (r.profile == ProfileType::SCurve || r.profile == ProfileType::Lspb) {
      for (int i = 0; i < kDof; ++i) {
        const ProfileLimits l = jointLimits(model, i);
        Profile own;
        if (r.profile == ProfileType::SCurve)
          own = *SCurveProfile::minimumTime(r.from[i], r.to[i], l);
        else
          own = *LspbProfile::minimumTime(r.from[i], r.to[i], l);
        if (own.duration() == 0) continue;
        const double k = own.duration() / move->duration;
        for (double f : {0.13, 0.5, 0.77}) {
          const double t = f * move->duration;
          EXPECT_NEAR(move->joints[static_cast<size_t>(i)].at(t).position, own.at(t * k).position,
                      1e-9);
          EXPECT_NEAR(move->joints[static_cast<size_t>(i)].at(t).velocity,
                      own.at(t * k).velocity * k, 1e-9);
        }
      }
    }
  }
}

TEST(Ptp, SpeedFractionScalesTheDurationByItsInverse) {
  const RobotModel model = test::robot("seed6r");
  JointMoveRequest r;
  r.to << 1, -0.5, 0.5, 0.66, -0.9, 1.5;
  for (ProfileType type : kAll) {
    r.profile = type;
    r.speed = 1;
    const double full = planJointMove(model, r)->duration;
    r.speed = 0.25;
    auto slow = planJointMove(model, r);
    ASSERT_TRUE(slow);
    EXPECT_NEAR(slow->duration, full / 0.25, 1e-9 * full) << profileTypeName(type);
  }
}

TEST(Ptp, FixedDurationIsHonouredAndOverLimitJointsAreNamed) {
  const RobotModel model = test::robot("seed6r");
  JointMoveRequest r;
  r.to << 1, -0.5, 0.5, 0.66, -0.9, 1.5;
  for (ProfileType type : kAll) {
    r.profile = type;
    r.duration = 0.3;  // far too short
    auto fast = planJointMove(model, r);
    ASSERT_TRUE(fast) << fast.error().message;
    EXPECT_DOUBLE_EQ(fast->duration, 0.3);
    EXPECT_EQ(fast->leading_joint, -1);
    ASSERT_FALSE(fast->warnings.empty());
    bool joint6_velocity = false;
    for (const LimitWarning& w : fast->warnings) {
      EXPECT_NE(w.message.find("joint " + std::to_string(w.joint + 1)), std::string::npos);
      EXPECT_GT(w.peak, w.limit);
      if (w.joint == 5 && w.quantity == "velocity") joint6_velocity = true;
    }
    EXPECT_TRUE(joint6_velocity) << profileTypeName(type);  // 1.5 rad in 0.3 s > pi rad/s
    r.duration = 10.0;
    auto slow = planJointMove(model, r);
    ASSERT_TRUE(slow);
    EXPECT_TRUE(slow->warnings.empty()) << profileTypeName(type);
    EXPECT_EQ(slow->at(10.0).q, r.to);
  }
}

TEST(Ptp, LspbWithDurationUsesTheReportsBlendRule) {
  const RobotModel model = test::robot("seed6r");
  JointMoveRequest r;
  r.to << 1, -0.5, 0.5, 0.66, -0.9, 1.5;
  r.profile = ProfileType::Lspb;
  r.duration = 2.0;
  auto move = planJointMove(model, r);
  ASSERT_TRUE(move);
  for (int i = 0; i < kDof; ++i) {
    const auto& l = std::get<LspbProfile>(move->joints[static_cast<size_t>(i)].variant());
    EXPECT_DOUBLE_EQ(l.blendTime(), 0.4);
    EXPECT_NEAR(l.cruiseVelocity(), r.to[i] / 1.6, 1e-15);
  }
  r.blend = 1.2;  // more than half of 2 s
  auto bad = planJointMove(model, r);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("more than half"), std::string::npos);
  // A blend without a duration: the shortest duration in which it works for every joint.
  r.duration.reset();
  r.blend = 0.3;
  auto shortest = planJointMove(model, r);
  ASSERT_TRUE(shortest);
  for (int i = 0; i < kDof; ++i) {
    const ProfilePeaks pk = shortest->joints[static_cast<size_t>(i)].peaks();
    EXPECT_LE(pk.velocity, model.limits(i).max_velocity * (1 + 1e-9));
    EXPECT_LE(pk.acceleration, model.limits(i).max_acceleration * (1 + 1e-9));
  }
  const ProfilePeaks lead = shortest->joints[static_cast<size_t>(shortest->leading_joint)].peaks();
  const JointLimits& ll = model.limits(shortest->leading_joint);
  EXPECT_NEAR(std::max(lead.velocity / ll.max_velocity, lead.acceleration / ll.max_acceleration),
              1.0, 1e-9);
}

TEST(Ptp, BoundaryVelocities) {
  const RobotModel model = test::robot("seed6r");
  JointMoveRequest r;
  r.to << 1, -0.5, 0.5, 0.66, -0.9, 1.5;
  r.from_velocity << 0.5, 0, 0, 0, 0, -0.2;
  r.to_velocity << 0.3, -0.1, 0, 0, 0.4, 0;
  for (ProfileType type : {ProfileType::Cubic, ProfileType::Quintic}) {
    r.profile = type;
    for (bool fixed : {true, false}) {
      if (fixed)
        r.duration = 3.0;
      else
        r.duration.reset();
      auto move = planJointMove(model, r);
      ASSERT_TRUE(move) << move.error().message;
      const JointState a = move->at(0), b = move->at(move->duration);
      for (int i = 0; i < kDof; ++i) {
        EXPECT_NEAR(a.qd[i], r.from_velocity[i], 1e-12);
        EXPECT_NEAR(b.qd[i], r.to_velocity[i], 1e-9);
        EXPECT_EQ(b.q[i], r.to[i]);
        const ProfilePeaks pk = move->joints[static_cast<size_t>(i)].peaks();
        if (!fixed) {
          EXPECT_LE(pk.velocity, model.limits(i).max_velocity * (1 + 1e-9));
          EXPECT_LE(pk.acceleration, model.limits(i).max_acceleration * (1 + 1e-9));
        }
      }
      if (!fixed) {
        auto shorter = planJointMove(model, [&] {
          JointMoveRequest q = r;
          q.duration = move->duration * (1 - 1e-6);
          return q;
        }());
        EXPECT_FALSE(shorter->warnings.empty());  // it is the minimum
      }
    }
  }
  r.duration.reset();
  r.profile = ProfileType::Lspb;
  auto refused = planJointMove(model, r);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("rest to rest"), std::string::npos);
}

TEST(Ptp, BadInputIsRefusedWithTheReason) {
  const RobotModel model = test::robot("seed6r");
  JointMoveRequest r;
  r.to << 4, 0, 0, 0, 0, 0;  // joint 1 beyond +180 deg
  auto out = planJointMove(model, r);
  ASSERT_FALSE(out);
  EXPECT_NE(out.error().message.find("joint 1"), std::string::npos);
  r.to.setZero();
  r.speed = 0;
  EXPECT_FALSE(planJointMove(model, r));
  r.speed = 1.5;
  EXPECT_FALSE(planJointMove(model, r));
  r.speed = 1;
  r.blend = 0.2;
  r.profile = ProfileType::Cubic;
  EXPECT_FALSE(planJointMove(model, r));
  r.blend.reset();
  r.duration = -1;
  EXPECT_FALSE(planJointMove(model, r));
  r.duration.reset();
  r.from[2] = std::nan("");
  EXPECT_FALSE(planJointMove(model, r));
}

TEST(Ptp, NoMotionIsAZeroLengthMove) {
  const RobotModel model = test::robot("seed6r");
  JointMoveRequest r;
  r.from << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6;
  r.to = r.from;
  for (ProfileType type : kAll) {
    r.profile = type;
    auto move = planJointMove(model, r);
    ASSERT_TRUE(move);
    EXPECT_EQ(move->duration, 0);
    EXPECT_EQ(move->at(0.5).q, r.from);
  }
}

}  // namespace
}  // namespace pickplace
