// The IK facade: the analytic solver when the model is of its class, the numeric one otherwise;
// base and tool frames, joint limits and 2 pi representatives on top of the raw branches.
#include "pickplace/kinematics/ik.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>

#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/kinematics/analytic_ik.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/kinematics/numeric_ik.hpp"

namespace pickplace {
namespace {

constexpr double kLimitTolerance = 1e-9;  // rad: round-off at a limit still counts as inside
constexpr int kMaxRepresentatives = 3;

double limitViolation(double v, double lo, double hi) {
  return v < lo ? lo - v : (v > hi ? v - hi : 0.0);
}

/// Per joint, what `representatives` needs, worked out once: the raw closed form gives angles
/// in [-pi, pi], so only a few multiples of 2 pi can land inside the limits, and for the usual
/// range of exactly one turn around zero the angle itself is the one representative.
struct JointRange {
  double lo = 0, hi = 0;
  bool one_turn_around_zero = false;  ///< lo <= -pi and hi >= pi and hi - lo <= 2 pi
  bool narrow = false;                ///< hi - lo < 2 pi: at most one representative
  int max_reps = 1;
};

JointRange jointRange(const JointLimits& lim) {
  JointRange r;
  r.lo = lim.min;
  r.hi = lim.max;
  const double two_pi = 2 * kPi;
  const bool wide = lim.max - lim.min > two_pi + kLimitTolerance;
  r.max_reps = wide ? kMaxRepresentatives : 1;
  r.one_turn_around_zero = !wide && lim.min <= -kPi && lim.max >= kPi;
  r.narrow = lim.max - lim.min < two_pi - 4 * kLimitTolerance;
  return r;
}

/// The values q + 2 pi k within [lo, hi] for an angle q in [-pi, pi] (up to max_reps, nearest
/// to ref first; a range of one turn or less holds one: -pi and +pi at its ends are the same
/// angle); when none is, the single value nearest to the range. Returns how many; `inside`
/// says which case. No libm rounding call.
int representativesOfRaw(double q, const JointRange& r, double ref,
                         std::array<double, kMaxRepresentatives>& out, bool& inside) {
  const double two_pi = 2 * kPi;
  if (r.one_turn_around_zero) {
    inside = true;
    // At +-pi both ends are the same angle: take the one nearer to ref.
    if (std::abs(q) > kPi - kLimitTolerance && (q > 0) != (ref > 0)) {
      const double other = q > 0 ? q - two_pi : q + two_pi;
      if (other >= r.lo - kLimitTolerance && other <= r.hi + kLimitTolerance) q = other;
    }
    out[0] = std::clamp(q, r.lo, r.hi);
    return 1;
  }
  if (r.narrow && q >= r.lo - kLimitTolerance && q <= r.hi + kLimitTolerance) {
    // A range shorter than a turn holds at most one representative: this one.
    inside = true;
    out[0] = std::clamp(q, r.lo, r.hi);
    return 1;
  }
  // k with q + 2 pi k inside: [k_lo, k_hi], by integer conversion (libm's ceil and floor are
  // calls; |q| <= pi and finite limits keep the quotients small).
  // k with q + 2 pi k inside: [k_lo, k_hi], rounded in doubles by the 1.5 * 2^52 shift (libm's
  // ceil and floor are calls, integer conversions a long chain; |q| <= pi and finite limits
  // keep the quotients small).
  constexpr double kInvTwoPi = 1 / (2 * kPi);
  constexpr double kShifter = 6755399441055744.0;
  const auto nearest = [](double x) { return (x + kShifter) - kShifter; };
  const double x_lo = (r.lo - kLimitTolerance - q) * kInvTwoPi;
  const double x_hi = (r.hi + kLimitTolerance - q) * kInvTwoPi;
  const double n_lo = nearest(x_lo), n_hi = nearest(x_hi);
  const double k_lo = n_lo < x_lo ? n_lo + 1 : n_lo;  // ceil
  const double k_hi = n_hi > x_hi ? n_hi - 1 : n_hi;  // floor
  if (k_lo > k_hi) {
    // None inside: the one just below lo or just above hi, whichever is nearer to the range.
    inside = false;
    const double below_lo = q + two_pi * (k_lo - 1), above_hi = q + two_pi * (k_hi + 1);
    out[0] = r.lo - below_lo <= above_hi - r.hi ? below_lo : above_hi;
    return 1;
  }
  inside = true;
  // Nearest to ref first, then outwards by distance.
  const double k_ref = std::clamp(nearest((ref - q) * kInvTwoPi), k_lo, k_hi);
  const int count = std::min(static_cast<int>(k_hi - k_lo) + 1, r.max_reps);
  out[0] = std::clamp(q + two_pi * k_ref, r.lo, r.hi);
  double below = k_ref - 1, above = k_ref + 1;
  for (int i = 1; i < count; ++i) {
    const bool take_below =
        above > k_hi ||
        (below >= k_lo && std::abs(q + two_pi * below - ref) <= std::abs(q + two_pi * above - ref));
    double k = above;
    if (take_below) {
      k = below;
      below -= 1;
    } else {
      above += 1;
    }
    out[static_cast<size_t>(i)] = std::clamp(q + two_pi * k, r.lo, r.hi);
  }
  return count;
}

}  // namespace

std::string branchLabel(const Branch& branch) {
  std::string s = branch.shoulder == Shoulder::Front ? "front" : "back";
  s += branch.elbow == Elbow::Up ? "/up" : "/down";
  s += branch.wrist == Wrist::NoFlip ? "/noflip" : "/flip";
  return s;
}

Result<Branch> parseBranch(const std::string& label) {
  for (int i = 0; i < kIkBranches; ++i) {
    const Branch b = branchFromIndex(i);
    if (branchLabel(b) == label) return b;
  }
  return fail(fmt::format(
      "unknown branch '{}': expected shoulder/elbow/wrist as front|back/up|down/noflip|flip, "
      "e.g. front/up/noflip",
      label));
}

double jointDistance(const JointVector& a, const JointVector& b, const JointVector& weights) {
  return (weights.array() * (a - b).array().square()).sum();
}

const IkSolution* nearestSolution(const IkResult& result, const JointVector& reference,
                                  const JointVector& weights) {
  const IkSolution* best = nullptr;
  double best_d = INFINITY;
  for (const IkSolution& s : result) {
    if (!s.within_limits) continue;
    const double d = jointDistance(s.q, reference, weights);
    if (d < best_d) {
      best_d = d;
      best = &s;
    }
  }
  return best;
}

std::string IkResult::describe() const {
  switch (failure) {
    case IkFailure::None: {
      int inside = 0;
      for (const IkSolution& s : *this) inside += s.within_limits ? 1 : 0;
      if (analytic) {
        return fmt::format("{} solution{}, {} within the joint limits", count,
                           count == 1 ? "" : "s", inside);
      }
      return fmt::format(
          "{} solution{} found by the numeric solver ({} iterations, {} restarts; position error "
          "{:.3g} mm, orientation error {:.3g} deg)",
          count, count == 1 ? "" : "s", iterations, restarts, position_error * 1e3,
          orientation_error * kRadToDeg);
    }
    case IkFailure::InvalidPose:
      if (invalid_reason == InvalidPoseReason::NotFinite)
        return "invalid pose: it contains a value that is not finite (NaN or inf)";
      return fmt::format(
          "invalid pose: the rotation is not orthonormal (max |R^T R - I|, |det R - 1| = {:.3g}; "
          "tolerance 1e-6)",
          rotation_error);
    case IkFailure::OutOfReach: {
      const char* where = "";
      switch (reach_bound) {
        case ReachBound::TooFar:
          where = analytic ? ": the wrist centre is beyond the stretched arm"
                           : ": the TCP is farther from the base than all links together reach";
          break;
        case ReachBound::TooNear:
          where = ": the wrist centre is too near the shoulder (inside the folded arm)";
          break;
        case ReachBound::ShoulderOffset:
          where = ": the wrist centre is nearer to axis 1 than the shoulder offset allows";
          break;
        case ReachBound::None:
          break;
      }
      return fmt::format("out of reach by {:.3f} mm{}", out_of_reach_by * 1e3, where);
    }
    case IkFailure::OrientationUnreachable:
      return "the position is reachable but the orientation is not: the wrist cannot turn the "
             "tool that way";
    case IkFailure::OutsideLimits:
      return fmt::format(
          "{} solution{}, none within the joint limits (the nearest leaves joint {} by {:.3f} "
          "deg)",
          count, count == 1 ? "" : "s", limit_joint + 1, limit_violation * kRadToDeg);
    case IkFailure::NoConvergence:
      return fmt::format(
          "no solution found: the numeric solver's best attempt misses by {:.3f} mm and {:.3f} "
          "deg after {} iterations and {} restarts (the pose is probably out of reach or outside "
          "the joint limits)",
          position_error * 1e3, orientation_error * kRadToDeg, iterations, restarts);
  }
  return "unknown failure";
}

struct IkSolver::Impl {
  RobotModel model;
  IkOptions options;
  std::optional<AnalyticIk> analytic;
  std::string why_not;
  Pose X_BW, X_TF;
  bool base_is_identity = false, tool_is_identity = false;
  std::array<JointRange, kDof> ranges;

  Impl(const RobotModel& m, const IkOptions& o) : model(m), options(o) {
    X_BW = model.baseFrame().inverse(Eigen::Isometry);
    X_TF = model.toolFrame().inverse(Eigen::Isometry);
    base_is_identity = X_BW.matrix() == Eigen::Matrix4d::Identity();
    tool_is_identity = X_TF.matrix() == Eigen::Matrix4d::Identity();
    for (int j = 0; j < kDof; ++j) ranges[static_cast<size_t>(j)] = jointRange(model.limits(j));
    if (options.force_numeric) {
      why_not = "the numeric solver was requested";
      return;
    }
    auto solver = AnalyticIk::create(model);
    if (solver) {
      analytic = *solver;
    } else {
      why_not = solver.error().message;
    }
  }

  bool validate(const Pose& X_WT, IkResult& out) const {
    if (!X_WT.matrix().allFinite()) {
      out.failure = IkFailure::InvalidPose;
      out.invalid_reason = InvalidPoseReason::NotFinite;
      return false;
    }
    const Rotation& R = X_WT.linear();
    const double err = std::max((R.transpose() * R - Rotation::Identity()).cwiseAbs().maxCoeff(),
                                std::abs(R.determinant() - 1.0));
    const auto& M = X_WT.matrix();
    const bool last_row_ok = M(3, 0) == 0 && M(3, 1) == 0 && M(3, 2) == 0 && M(3, 3) == 1;
    if (!(err < 1e-6) || !last_row_ok) {
      out.failure = IkFailure::InvalidPose;
      out.invalid_reason = InvalidPoseReason::NotOrthonormal;
      out.rotation_error = err;
      return false;
    }
    return true;
  }

  void solveAnalytic(const Pose& X_WT, const JointVector& reference, IkResult& out) const {
    Pose X_BF = X_WT;
    if (!base_is_identity) X_BF = X_BW * X_BF;
    if (!tool_is_identity) X_BF = X_BF * X_TF;
    AnalyticIkSolutions raw;
    analytic->solve(X_BF, reference, raw);
    if (raw.valid_count == 0) {
      out.failure = raw.failure;
      out.reach_bound = raw.reach_bound;
      out.out_of_reach_by = raw.out_of_reach_by;
      return;
    }
    // Per branch and joint: the representatives within the limits. First pass: the one nearest
    // to the reference per joint (every branch once); second pass: the other combinations.
    // A joint whose range is one turn around zero is its own representative (raw angles are in
    // [-pi, pi]) unless it sits at +-pi: most joints of most arms cost one comparison.
    std::array<std::array<std::array<double, kMaxRepresentatives>, kDof>, kIkBranches> reps;
    std::array<std::array<int, kDof>, kIkBranches> nreps;
    std::array<bool, kIkBranches> inside{}, several{};
    double best_violation = INFINITY;
    for (size_t b = 0; b < static_cast<size_t>(kIkBranches); ++b) {
      if (!raw.valid[b]) continue;
      if (out.count >= kMaxIkSolutions) {
        out.truncated = true;
        break;
      }
      IkSolution& sol = out.solutions[static_cast<size_t>(out.count++)];
      sol = raw.solutions[b];
      inside[b] = true;
      double violation = 0;
      int worst_joint = -1;
      double worst = 0;
      for (int j = 0; j < kDof; ++j) {
        const auto ji = static_cast<size_t>(j);
        const JointRange& range = ranges[ji];
        nreps[b][ji] = 1;
        reps[b][ji][0] = sol.q[j];
        if (range.one_turn_around_zero && std::abs(sol.q[j]) < kPi - kLimitTolerance) continue;
        bool in = false;
        nreps[b][ji] = representativesOfRaw(sol.q[j], range, reference[j], reps[b][ji], in);
        sol.q[j] = reps[b][ji][0];
        several[b] = several[b] || nreps[b][ji] > 1;
        if (!in) {
          inside[b] = false;
          const double v = limitViolation(sol.q[j], range.lo, range.hi);
          violation += v;
          if (v > worst) {
            worst = v;
            worst_joint = j;
          }
        }
      }
      sol.within_limits = inside[b];
      if (!inside[b] && violation < best_violation) {
        best_violation = violation;
        out.limit_joint = worst_joint;
        out.limit_violation = worst;
      }
    }
    for (size_t b = 0; b < static_cast<size_t>(kIkBranches); ++b) {
      if (!raw.valid[b] || !inside[b] || !several[b]) continue;
      std::array<int, kDof> pick{};
      // Mixed-radix count over the representatives, skipping the all-first combination.
      while (true) {
        size_t j = 0;
        while (j < static_cast<size_t>(kDof)) {
          if (++pick[j] < nreps[b][j]) break;
          pick[j] = 0;
          ++j;
        }
        if (j == static_cast<size_t>(kDof)) break;
        if (out.count >= kMaxIkSolutions) {
          out.truncated = true;
          break;
        }
        IkSolution& sol = out.solutions[static_cast<size_t>(out.count++)];
        sol = raw.solutions[b];
        for (size_t k = 0; k < static_cast<size_t>(kDof); ++k) {
          sol.q[static_cast<Eigen::Index>(k)] = reps[b][k][static_cast<size_t>(pick[k])];
        }
        sol.within_limits = true;
      }
    }
    bool any_inside = false;
    for (const IkSolution& s : out) any_inside = any_inside || s.within_limits;
    if (!any_inside) out.failure = IkFailure::OutsideLimits;
  }

  void solveNumeric(const Pose& X_WT, const JointVector& reference, IkResult& out) const {
    out.analytic = false;
    const double excess = reachExcess(model, X_WT);
    if (excess > 0) {
      out.failure = IkFailure::OutOfReach;
      out.reach_bound = ReachBound::TooFar;
      out.out_of_reach_by = excess;
      return;
    }
    NumericIkOptions no;
    no.max_iterations = options.max_iterations;
    no.max_restarts = 0;
    no.position_tolerance = options.position_tolerance;
    no.orientation_tolerance = options.orientation_tolerance;
    std::mt19937_64 rng(options.seed);
    const int wanted = std::clamp(options.numeric_solutions, 1, kMaxIkSolutions);
    NumericIkResult best;
    bool have_best = false;
    for (int start = 0; start <= options.max_restarts && out.count < wanted; ++start) {
      JointVector q0 = reference;
      if (start > 0) {
        for (int i = 0; i < kDof; ++i) {
          const JointLimits& lim = model.limits(i);
          std::uniform_real_distribution<double> u(std::max(lim.min, -kPi), std::min(lim.max, kPi));
          q0[i] = u(rng);
        }
      }
      no.free_of_limits = start % 2 == 1;  // every other restart free of the limits
      const NumericIkResult r = solveNumericIkOnce(model, X_WT, q0, no);
      out.iterations += r.iterations;
      out.restarts = start;
      if (!have_best || (r.success && !best.success) ||
          (!best.success && r.position_error + 0.1 * r.orientation_error <
                                best.position_error + 0.1 * best.orientation_error)) {
        best = r;
        have_best = true;
      }
      if (!r.success) continue;
      bool duplicate = false;
      for (const IkSolution& s : out) duplicate = duplicate || (s.q - r.q).norm() < 1e-6;
      if (duplicate) continue;
      IkSolution& sol = out.solutions[static_cast<size_t>(out.count++)];
      sol.q = r.q;
      sol.has_branch = false;
      sol.within_limits = model.withinLimits(r.q);
      sol.singularity = {};
    }
    out.position_error = best.position_error;
    out.orientation_error = best.orientation_error;
    if (out.count == 0) out.failure = IkFailure::NoConvergence;
  }
};

IkSolver::IkSolver(const RobotModel& model, const IkOptions& options)
    : impl_(new Impl(model, options)) {}
IkSolver::IkSolver(const IkSolver& other) : impl_(new Impl(*other.impl_)) {}
IkSolver& IkSolver::operator=(const IkSolver& other) {
  if (this != &other) *impl_ = *other.impl_;
  return *this;
}
IkSolver::~IkSolver() {
  delete impl_;
}

bool IkSolver::isAnalytic() const {
  return impl_->analytic.has_value();
}
const std::string& IkSolver::whyNotAnalytic() const {
  return impl_->why_not;
}
const RobotModel& IkSolver::model() const {
  return impl_->model;
}

IkResult IkSolver::solveAll(const Pose& X_WT, const JointVector& reference) const {
  IkResult out;
  out.analytic = isAnalytic();
  if (!impl_->validate(X_WT, out)) return out;
  const JointVector ref = reference.allFinite() ? reference : JointVector::Zero();
  if (impl_->analytic) {
    impl_->solveAnalytic(X_WT, ref, out);
  } else {
    impl_->solveNumeric(X_WT, ref, out);
  }
  return out;
}

Result<IkSolution> IkSolver::solveNearest(const Pose& X_WT, const JointVector& reference,
                                          const JointVector& weights) const {
  const IkResult result = solveAll(X_WT, reference);
  if (const IkSolution* s = nearestSolution(result, reference, weights)) return *s;
  return fail(result.describe());
}

Result<IkSolution> IkSolver::solveBranch(const Pose& X_WT, const Branch& branch,
                                         const JointVector& reference) const {
  if (!isAnalytic()) {
    return fail(fmt::format("robot {} has no analytic solver, so no branches ({})",
                            impl_->model.name(), impl_->why_not));
  }
  const IkResult result = solveAll(X_WT, reference);
  const IkSolution* best = nullptr;
  double best_d = INFINITY;
  bool branch_exists = false;
  for (const IkSolution& s : result) {
    if (!(s.branch == branch)) continue;
    branch_exists = true;
    if (!s.within_limits) continue;
    const double d = jointDistance(s.q, reference);
    if (d < best_d) {
      best_d = d;
      best = &s;
    }
  }
  if (best) return *best;
  if (result.empty()) return fail(result.describe());
  if (!branch_exists)
    return fail(fmt::format("branch {} has no solution for this pose", branchLabel(branch)));
  return fail(fmt::format("the {} solution is outside the joint limits", branchLabel(branch)));
}

}  // namespace pickplace
