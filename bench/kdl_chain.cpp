#include "kdl_chain.hpp"

#include <kdl/chainfksolverpos_recursive.hpp>

#include <cstdio>
#include <cstdlib>
#include <random>

#include "pickplace/kinematics/forward_kinematics.hpp"

namespace pickplace::bench {

KDL::Frame toKdl(const Pose& X) {
  const auto& R = X.linear();
  const auto& p = X.translation();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                  R(2, 1), R(2, 2)),
                    KDL::Vector(p.x(), p.y(), p.z()));
}

Pose fromKdl(const KDL::Frame& F) {
  Pose X = Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c)
      X.linear()(r, c) = F.M(static_cast<unsigned>(r), static_cast<unsigned>(c));
    X.translation()[r] = F.p(r);
  }
  return X;
}

KDL::JntArray toKdl(const JointVector& q) {
  KDL::JntArray out(kDof);
  for (int i = 0; i < kDof; ++i) out(static_cast<unsigned>(i)) = q[i];
  return out;
}

namespace {

KDL::Frame modifiedFixedPart(const DhRow& row) {
  return KDL::Frame(KDL::Rotation::RotX(row.alpha)) * KDL::Frame(KDL::Vector(row.a, 0, 0));
}

void checkAgainstOurs(const RobotModel& model, const KDL::Chain& chain) {
  KDL::ChainFkSolverPos_recursive fk(chain);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int n = 0; n < 20; ++n) {
    JointVector q;
    for (int i = 0; i < kDof; ++i) q[i] = u(rng);
    KDL::Frame F;
    fk.JntToCart(toKdl(q), F);
    const Pose ours = forwardKinematics(model, q);
    const double error = (fromKdl(F).matrix() - ours.matrix()).cwiseAbs().maxCoeff();
    if (error > 1e-12) {
      std::fprintf(stderr, "kdlChain(%s): KDL pose differs from ours by %g\n", model.name().c_str(),
                   error);
      std::abort();
    }
  }
}

}  // namespace

KDL::Chain kdlChain(const RobotModel& model) {
  KDL::Chain chain;
  const bool modified = model.convention() == DhConvention::Modified;
  KDL::Frame lead = toKdl(model.baseFrame());
  if (modified) lead = lead * modifiedFixedPart(model.dh(0));
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), lead));
  for (int i = 0; i < kDof; ++i) {
    const DhRow& row = model.dh(i);
    KDL::Frame tip;
    if (modified) {
      tip = KDL::Frame(KDL::Vector(0, 0, row.d));
      if (i + 1 < kDof) tip = tip * modifiedFixedPart(model.dh(i + 1));
    } else {
      tip = KDL::Frame::DH(row.a, row.alpha, row.d, 0.0);
    }
    if (i + 1 == kDof) tip = tip * toKdl(model.toolFrame());
    tip = KDL::Frame(KDL::Rotation::RotZ(row.theta_offset)) * tip;
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), tip));
  }
  checkAgainstOurs(model, chain);
  return chain;
}

}  // namespace pickplace::bench
