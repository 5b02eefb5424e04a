// The line planner's refinement: the TCP of the interpolated joints is checked at every
// interval's midpoint, and a knot added there (IK on the branch) where it leaves the line by
// more than kLineTolerance or kAngleTolerance; the derivatives are redone after each pass. For
// the re-timing grid, also where dq/dsigma changes by more than kBendChange between two knots
// (next to a singularity, where it grows without bound, the grid gets geometrically finer).
#include <algorithm>
#include <utility>

#include "motion/hermite.hpp"
#include "motion/lin_passes.hpp"
#include "pickplace/core/rotation.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"

namespace pickplace::detail {
namespace {

constexpr double kLineTolerance = 1e-7;   ///< m: TCP off the line between knots
constexpr double kAngleTolerance = 1e-6;  ///< rad
constexpr int kRefinePasses = 8;
constexpr double kBendChange = 0.05;    ///< of dq/dsigma between two grid knots: bisected above
constexpr double kMinBendSigma = 1e-7;  ///< bisection floor of a bend
constexpr int kBendPasses = 16;

/// Bisects every interval `split(a, b)` asks for, with a knot at its midpoint (IK on the branch
/// from a), and redoes the derivatives, for up to `passes` passes or until none is split.
/// `split` answers whether to split, or the failure that stops the line.
template <class Split>
Result<void> bisectWhere(const RobotModel& model, const Twist& twist, const Profile& nominal,
                         LineIk& ik, LinKnots& knots, int passes, Split&& split) {
  for (int pass = 0; pass < passes; ++pass) {
    bool refined = false;
    LinKnots out;
    out.reserve(knots.size() + 8);
    for (size_t k = 0; k + 1 < knots.size(); ++k) {
      const LinKnot& a = knots[k];
      const LinKnot& b = knots[k + 1];
      out.push_back(a);
      const double mid = 0.5 * (a.sigma + b.sigma);
      const Result<bool> wanted = split(a, b, mid);
      if (!wanted) return tl::unexpected(wanted.error());
      if (!*wanted) continue;
      auto s = ik.solveAt(mid, a.q);
      if (!s) return ik.locateFailure(a.sigma, a.q, mid, s.error());
      out.push_back({mid, s->q, JointVector::Zero(), JointVector::Zero(),
                     nominalTime(nominal, mid, a.t_nominal, b.t_nominal)});
      refined = true;
    }
    out.push_back(knots.back());
    if (!refined) break;
    knots = std::move(out);
    differentiateKnots(model, twist, knots);
  }
  return {};
}

}  // namespace

Result<void> refineOnLine(const RobotModel& model, const LinLine& line, const Twist& twist,
                          const Profile& nominal, LineIk& ik, const LinFailure& failure,
                          LinKnots& knots) {
  return bisectWhere(model, twist, nominal, ik, knots, kRefinePasses,
                     [&](const LinKnot& a, const LinKnot& b, double mid) -> Result<bool> {
                       const Hermite H = hermiteBetween(a, b, 0.5, kPosition);
                       const Pose X = forwardKinematics(model, H.p), Xl = line.at(mid);
                       const double dp = (X.translation() - Xl.translation()).norm();
                       const double da = rotationAngleBetween(X.linear(), Xl.linear());
                       if (dp <= kLineTolerance && da <= kAngleTolerance) return false;
                       if (b.sigma - a.sigma < kMinSigmaStep) {
                         return failure.at(mid,
                                           "the joints cannot keep the TCP on the line (singular)",
                                           ErrorKind::Singularity);
                       }
                       return true;
                     });
}

Result<void> refineBends(const RobotModel& model, const Twist& twist, const Profile& nominal,
                         LineIk& ik, LinKnots& knots) {
  return bisectWhere(model, twist, nominal, ik, knots, kBendPasses,
                     [](const LinKnot& a, const LinKnot& b, double) -> Result<bool> {
                       const double scale =
                           std::max(a.dq.cwiseAbs().maxCoeff(), b.dq.cwiseAbs().maxCoeff());
                       return (b.dq - a.dq).cwiseAbs().maxCoeff() > kBendChange * scale &&
                              b.sigma - a.sigma >= kMinBendSigma;
                     });
}

}  // namespace pickplace::detail
