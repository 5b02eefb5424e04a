// The line planner's knot sampling: IK at the knots sigma_k = sigma(k T / N), N = ceil(T /
// sample_period), each on the start branch nearest to the previous knot. An interval whose
// joints move more than kMaxKnotStep is bisected: a continuous fast passage gets denser knots,
// a jump that does not shrink is a singularity crossing. Each knot takes whichever of the two
// wrist solutions of the start's shoulder and elbow is nearest to the knot before: a line
// through the wrist singularity that the joints follow continuously goes on, with the wrist
// label flipped, and its flips are reported. Where IK fails (out of reach, a joint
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

namespace {

/// The raw solution moved to the 2 pi representatives nearest to `reference`, or why one of its
/// joints is outside the limits.
Result<IkSolution> nearestRepresentative(IkSolution sol, const JointVector& reference,
                                         const JointVector& q_min, const JointVector& q_max) {
  for (int i = 0; i < kDof; ++i) {
    // The 2 pi representative nearest to the previous knot; another one within the limits
    // would be a 2 pi jump, so a nearest one outside them ends the line.
    double q = sol.q[i] + 2 * kPi * std::round((reference[i] - sol.q[i]) / (2 * kPi));
    // A joint that jumps anyway (half a turn at a wrist singularity) is not stopped by its
    // limit: take the representative within them and let the continuity check name the jump,
    // whichever way the rounding put the jump.
    const double other = q < q_min[i] ? q + 2 * kPi : q - 2 * kPi;
    if ((q < q_min[i] || q > q_max[i]) && std::abs(q - reference[i]) > kPi / 2 &&
        other >= q_min[i] && other <= q_max[i])
      q = other;
    if (q < q_min[i] || q > q_max[i])
      return fail(ErrorKind::Limit,
                  fmt::format("joint {} reaches its limit ({:.2f} deg, range [{:.1f}, "
                              "{:.1f}] deg)",
                              i + 1, q * kRadToDeg, q_min[i] * kRadToDeg, q_max[i] * kRadToDeg));
    sol.q[i] = q;
  }
  sol.within_limits = true;
  return sol;
}

double largestStep(const JointVector& a, const JointVector& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

}  // namespace

Result<IkSolution> LineIk::solveAt(double sigma, const JointVector& reference) {
  ++solves_;
  const Pose X = line_.at(sigma);
  // Both wrist solutions of the start's shoulder and elbow, the one nearest to the previous
  // knot kept. Away from the wrist singularity the other is half a turn of joints 4 and 6
  // away, so this is the start's branch; where the wrist straightens (joint 5 through its
  // singular angle) the joints go on continuously while the branch label flips, and the
  // nearest solution is the one on the other side. A line that needs a jump still gets one
  // from both, and the continuity check of sampleKnots refuses it.
  const int wrists[2] = {branch_index_, branch_index_ ^ 1};
  if (raw_) {
    raw_->solve(X_BW * X * X_TF, reference, scratch_, branch_index_);
    std::optional<Result<IkSolution>> best;
    for (int index : wrists) {
      if (!scratch_.valid[static_cast<size_t>(index)]) continue;
      auto sol = nearestRepresentative(scratch_.solutions[static_cast<size_t>(index)], reference,
                                       q_min_, q_max_);
      if (!best ||
          (sol && (!*best || largestStep(sol->q, reference) < largestStep((*best)->q, reference))))
        best = std::move(sol);
    }
    if (best) return std::move(*best);
  }
  if (!ik_.isAnalytic()) return ik_.solveNearest(X, reference);
  auto own = ik_.solveBranch(X, branch_, reference);
  Branch flipped = branch_;
  flipped.wrist = flipped.wrist == Wrist::Flip ? Wrist::NoFlip : Wrist::Flip;
  auto other = ik_.solveBranch(X, flipped, reference);
  if (other && (!own || largestStep(other->q, reference) < largestStep(own->q, reference)))
    return other;
  return own;
}

double LineIk::locateWristFlip(double before, JointVector q_before, double after, Wrist wrist) {
  for (int it = 0; it < 40 && after - before > 1e-9; ++it) {
    const double mid = 0.5 * (before + after);
    auto s = solveAt(mid, q_before);
    if (s && s->has_branch && s->branch.wrist == wrist) {
      before = mid;
      q_before = s->q;
    } else {
      after = mid;
    }
  }
  return 0.5 * (before + after);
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

namespace {

/// A knot to append after the last accepted one; a knot whose interval is too coarse gets a
/// midpoint pushed in front of it.
struct Pending {
  double sigma;
  JointVector q;
  double t;  ///< nominal time, NaN for inserted midpoints and grid knots (found by bisection)
  Wrist wrist = Wrist::NoFlip;
};

/// How finely the knots follow the joints.
struct KnotSpacing {
  double h_min;       ///< nominal-time knots closer than this in sigma are skipped
  double bend_step;   ///< rad: a larger joint change between two knots is bisected...
  double bend_sigma;  ///< ...while the interval is longer than this
  bool find_flips;    ///< locate the wrist flips (the first sampling; the grid has them)
};

/// The knots at `targets` (the stack: the last one is the next, sigma increasing towards the
/// front), bisected where the joints jump or bend.
Result<void> sampleTargets(LineIk& ik, const NominalTiming& timing, std::vector<Pending> stack,
                           const KnotSpacing& spacing, const LinFailure& failure, LinKnots& knots,
                           std::vector<double>& wrist_flips) {
  const double T_nominal = timing.duration;
  const Profile& nominal = timing.profile;
  Wrist wrist = ik.branch().wrist;  // of the last accepted knot
  while (!stack.empty()) {
    Pending next = stack.back();
    const LinKnot& prev = knots.back();
    // Knots of the time grid closer than h_min (the slow start and end of the profile) are
    // skipped: the interpolation covers them, and finite differences over tiny steps would only
    // amplify rounding noise. Inserted midpoints and the end are always kept.
    const bool is_grid = !std::isnan(next.t) && next.sigma < 1.0;
    if (!(next.sigma > prev.sigma) || (is_grid && (next.sigma - prev.sigma < spacing.h_min ||
                                                   1.0 - next.sigma < spacing.h_min))) {
      stack.pop_back();
      continue;
    }
    if (std::isnan(next.q[0])) {
      auto s = ik.solveAt(next.sigma, prev.q);
      if (!s) return ik.locateFailure(prev.sigma, prev.q, next.sigma, s.error());
      next.q = s->q;
      next.wrist = s->has_branch ? s->branch.wrist : wrist;
      stack.back().q = next.q;
      stack.back().wrist = next.wrist;
    }
    const double step = (next.q - prev.q).cwiseAbs().maxCoeff();
    const bool bent = step > spacing.bend_step && next.sigma - prev.sigma > spacing.bend_sigma;
    if (step > kMaxKnotStep || bent) {
      if (step > kMaxKnotStep && next.sigma - prev.sigma < kMinSigmaStep) {
        int joint = 0;
        (next.q - prev.q).cwiseAbs().maxCoeff(&joint);
        return failure.at(prev.sigma,
                          fmt::format("passes through a singularity: joint {} jumps by {:.1f} deg "
                                      "(the {} branch cannot be followed continuously, with "
                                      "either wrist)",
                                      joint + 1, step * 180 / 3.14159265358979323846,
                                      ik.analytic() ? branchLabel(ik.branch()) : "numeric"),
                          ErrorKind::Singularity);
      }
      // The far knot is solved again from the knot before it once the midpoints are in: near
      // the wrist singularity its nearest solution depends on how the joints got there (a
      // half turn of joints 4 and 6 before it puts it on the other wrist).
      stack.back().q = JointVector::Constant(NAN);
      stack.push_back(
          {0.5 * (prev.sigma + next.sigma), JointVector::Constant(NAN), NAN, Wrist::NoFlip});
      continue;
    }
    stack.pop_back();
    const double t_next =
        std::isnan(next.t) ? nominalTime(nominal, next.sigma, prev.t_nominal, T_nominal) : next.t;
    if (spacing.find_flips && next.wrist != wrist) {  // the wrist went through its singularity
      wrist_flips.push_back(ik.locateWristFlip(prev.sigma, prev.q, next.sigma, wrist));
      wrist = next.wrist;
    }
    knots.push_back({next.sigma, next.q, JointVector::Zero(), JointVector::Zero(), t_next});
  }
  return {};
}

constexpr double kGridSpacing = 1e-4;    ///< m of TCP travel per grid knot
constexpr double kGridAngle = 1e-3;      ///< rad of TCP rotation per grid knot
constexpr int kMinGridKnots = 200;       ///< grid knots of the shortest line
constexpr double kGridJointStep = 5e-3;  ///< rad between grid knots, bisected above
constexpr double kGridBendSigma = 1e-7;  ///< bisection floor of a bend

}  // namespace

Result<void> sampleKnots(LineIk& ik, const NominalTiming& timing, const JointVector& start,
                         double sample_period, const LinFailure& failure, LinKnots& knots,
                         std::vector<double>& wrist_flips) {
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
  std::vector<Pending> stack;
  stack.reserve(static_cast<size_t>(n) + 16);
  for (int k = n; k >= 1; --k) {
    const double sigma = k == n ? 1.0 : nominal.at(T_nominal * k / n).position;
    stack.push_back({sigma, JointVector::Constant(NAN), T_nominal * k / n, ik.branch().wrist});
  }
  return sampleTargets(ik, timing, std::move(stack), {h_min, kMaxKnotStep, 0, true}, failure, knots,
                       wrist_flips);
}

Result<void> sampleGridKnots(LineIk& ik, const LinLine& line, const NominalTiming& timing,
                             const JointVector& start, const LinFailure& failure, LinKnots& knots) {
  const double wanted = std::max({std::ceil(line.length / kGridSpacing),
                                  std::ceil(line.angle / kGridAngle), double{kMinGridKnots}});
  const int n = static_cast<int>(std::min(wanted, kMaxLinKnots));
  knots.clear();
  knots.reserve(static_cast<size_t>(n) + 16);
  knots.push_back({0, start, JointVector::Zero(), JointVector::Zero()});
  std::vector<Pending> stack;
  stack.reserve(static_cast<size_t>(n) + 16);
  for (int k = n; k >= 1; --k)
    stack.push_back({k == n ? 1.0 : double(k) / n, JointVector::Constant(NAN), NAN});
  std::vector<double> wrist_flips;  // found (and said) by the first sampling already
  return sampleTargets(ik, timing, std::move(stack), {0, kGridJointStep, kGridBendSigma, false},
                       failure, knots, wrist_flips);
}

}  // namespace pickplace::detail
