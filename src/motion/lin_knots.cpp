// The line planner's knot sampling: IK at the knots sigma_k = sigma(k T / N), N = ceil(T /
// sample_period), each on the start branch nearest to the previous knot. An interval whose
// joints move more than kMaxKnotStep is bisected: a continuous fast passage gets denser knots,
// a jump that does not shrink is a singularity crossing. Where IK fails (out of reach, a joint
// limit), bisection locates where along the line.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "motion/lin_passes.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/kinematics/dh_of_chain.hpp"

namespace pickplace::detail {
namespace {

constexpr double kMaxKnotStep = 0.05;  ///< rad: joint change that triggers bisection

}  // namespace

LineIk::LineIk(const RobotModel& model, const IkSolver& ik, const LinLine& line,
               const Branch& branch, const LinFailure& failure)
    : ik_(ik), line_(line), failure_(failure), branch_(branch) {
  // The closed form works in the frames of the model's DH rows (a URDF's differ from its own).
  const auto dh = closedFormModel(model);
  if (ik.isAnalytic() && dh) {
    auto a = AnalyticIk::create(*dh);
    if (a) raw_ = std::move(*a);
  }
  X_BW = dh ? dh->baseFrame().inverse() : model.baseFrame().inverse();
  X_TF = dh ? dh->toolFrame().inverse() : model.toolFrame().inverse();
  branch_index_ = branchIndex(branch);
  q_min_ = model.minPositions();
  q_max_ = model.maxPositions();
}

Result<IkSolution> LineIk::solveAt(double sigma, const JointVector& reference) {
  ++solves_;
  const Pose X = line_.at(sigma);
  if (raw_) {
    raw_->solve(X_BW * X * X_TF, reference, scratch_, branch_index_);
    if (scratch_.valid[static_cast<size_t>(branch_index_)]) {
      IkSolution sol = scratch_.solutions[static_cast<size_t>(branch_index_)];
      for (int i = 0; i < kDof; ++i) {
        // The 2 pi representative nearest to the previous knot; another one within the
        // limits would be a 2 pi jump, so a nearest one outside them ends the line.
        double q = sol.q[i] + 2 * kPi * std::round((reference[i] - sol.q[i]) / (2 * kPi));
        // A joint that jumps anyway (half a turn at a wrist singularity) is not stopped by
        // its limit: take the representative within them and let the continuity check
        // name the jump, whichever way the rounding put the jump.
        const double other = q < q_min_[i] ? q + 2 * kPi : q - 2 * kPi;
        if ((q < q_min_[i] || q > q_max_[i]) && std::abs(q - reference[i]) > kPi / 2 &&
            other >= q_min_[i] && other <= q_max_[i])
          q = other;
        if (q < q_min_[i] || q > q_max_[i])
          return fail(
              ErrorKind::Limit,
              fmt::format("joint {} reaches its limit ({:.2f} deg, range [{:.1f}, "
                          "{:.1f}] deg)",
                          i + 1, q * kRadToDeg, q_min_[i] * kRadToDeg, q_max_[i] * kRadToDeg));
        sol.q[i] = q;
      }
      sol.within_limits = true;
      return sol;
    }
  }
  if (ik_.isAnalytic()) return ik_.solveBranch(X, branch_, reference);
  return ik_.solveNearest(X, reference);
}

tl::unexpected<Error> LineIk::locateFailure(double good, JointVector q_good, double bad,
                                            const Error& why) {
  for (int it = 0; it < 30 && bad - good > 1e-7; ++it) {
    const double mid = 0.5 * (good + bad);
    auto s = solveAt(mid, q_good);
    if (s) {
      good = mid;
      q_good = s->q;
    } else {
      bad = mid;  // keep the reason of the sample that failed first: it says by how much
    }
  }
  return failure_.at(bad, why.message, why.kind);
}

Result<void> sampleKnots(LineIk& ik, const NominalTiming& timing, const JointVector& start,
                         double sample_period, const LinFailure& failure, LinKnots& knots) {
  const double T_nominal = timing.duration;
  const Profile& nominal = timing.profile;
  if (!(T_nominal / sample_period <= kMaxLinKnots)) {
    return fail(ErrorKind::Limit,
                fmt::format("lin: the line takes {:.6g} s at its speed limits, more than {:.0f} IK "
                            "samples of {:g} s (the cap, {:.0f} s): a higher speed",
                            T_nominal, kMaxLinKnots, sample_period, kMaxLinKnots * sample_period));
  }
  const int n = std::max(2, static_cast<int>(std::ceil(T_nominal / sample_period - 1e-9)));
  const double h_min = std::min(1e-7, 0.25 / n);
  knots.reserve(static_cast<size_t>(n) + 16);
  knots.push_back({0, start, JointVector::Zero(), JointVector::Zero()});
  // Pending knots (sigma, q) to append after the last accepted one, processed in order; a knot
  // whose interval is too coarse gets a midpoint pushed in front of it.
  struct Pending {
    double sigma;
    JointVector q;
    double t;  ///< nominal time, NaN for inserted midpoints
  };
  std::vector<Pending> stack;
  for (int k = n; k >= 1; --k) {
    const double sigma = k == n ? 1.0 : nominal.at(T_nominal * k / n).position;
    stack.push_back({sigma, JointVector::Constant(NAN), T_nominal * k / n});
  }
  while (!stack.empty()) {
    Pending next = stack.back();
    const LinKnot& prev = knots.back();
    // Knots of the time grid closer than h_min (the slow start and end of the profile) are
    // skipped: the interpolation covers them, and finite differences over tiny steps would only
    // amplify rounding noise. Inserted midpoints and the end are always kept.
    const bool is_grid = !std::isnan(next.t) && next.sigma < 1.0;
    if (!(next.sigma > prev.sigma) ||
        (is_grid && (next.sigma - prev.sigma < h_min || 1.0 - next.sigma < h_min))) {
      stack.pop_back();
      continue;
    }
    if (std::isnan(next.q[0])) {
      auto s = ik.solveAt(next.sigma, prev.q);
      if (!s) return ik.locateFailure(prev.sigma, prev.q, next.sigma, s.error());
      next.q = s->q;
      stack.back().q = next.q;
    }
    const double step = (next.q - prev.q).cwiseAbs().maxCoeff();
    if (step > kMaxKnotStep) {
      if (next.sigma - prev.sigma < kMinSigmaStep) {
        int joint = 0;
        (next.q - prev.q).cwiseAbs().maxCoeff(&joint);
        return failure.at(prev.sigma,
                          fmt::format("passes through a singularity: joint {} jumps by {:.1f} deg "
                                      "(the {} branch cannot be followed continuously)",
                                      joint + 1, step * 180 / 3.14159265358979323846,
                                      ik.analytic() ? branchLabel(ik.branch()) : "numeric"),
                          ErrorKind::Singularity);
      }
      stack.push_back({0.5 * (prev.sigma + next.sigma), JointVector::Constant(NAN), NAN});
      continue;
    }
    stack.pop_back();
    const double t_next =
        std::isnan(next.t) ? nominalTime(nominal, next.sigma, prev.t_nominal, T_nominal) : next.t;
    knots.push_back({next.sigma, next.q, JointVector::Zero(), JointVector::Zero(), t_next});
  }
  return {};
}

}  // namespace pickplace::detail
