// The IK facade: the analytic solver when the model is of its class, the numeric one otherwise;
// base and tool frames, joint limits and 2 pi representatives on top of the raw branches.
// The analytic answer in steps: the raw branches in lanes, every joint's 2 pi representatives
// within its limits, one solution per branch with the nearest ones, the other combinations,
// and where none is within the limits, which joint leaves them least.
#include "pickplace/kinematics/ik.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>

#include "kinematics/analytic_ik_general.hpp"
#include "kinematics/analytic_ik_lanes.hpp"
#include "kinematics/analytic_ik_ur.hpp"
#include "kinematics/joint_representatives.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/kinematics/analytic_ik.hpp"
#include "pickplace/kinematics/dh_of_chain.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/kinematics/numeric_ik.hpp"

namespace pickplace {
namespace {

/// By how much v leaves [lo, hi] (0 inside); max rather than ?: so that it does not branch.
double limitViolation(double v, double lo, double hi) {
  return std::max(lo - v, 0.0) + std::max(v - hi, 0.0);
}

using JointRanges = std::array<detail::JointRange, kDof>;

/// The 2 pi representatives of every joint of the 8 raw branches, and per lane (bit lane):
/// every joint within its limits, several representatives of some joint.
struct BranchRepresentatives {
  std::array<detail::Representatives, kDof> joint;
  int inside = 0;
  int several = 0;
};

void findRepresentatives(const AnalyticIkLanes& lanes, const JointRanges& ranges,
                         const JointVector& reference, BranchRepresentatives& out) {
  for (size_t j = 0; j < static_cast<size_t>(kDof); ++j) {
    detail::representatives(lanes.q[j], ranges[j], reference[static_cast<Eigen::Index>(j)],
                            out.joint[j]);
  }
  out.inside = lanes.valid;
  out.several = 0;
  for (const detail::Representatives& r : out.joint) {
    out.inside &= r.inside;
    out.several |= r.several;
  }
  out.several &= out.inside;
}

/// Where the first pass put each lane's solution.
using FirstOfLane = std::array<size_t, kIkBranches>;

/// First pass: one solution per valid branch, in branch order, with the representative of every
/// joint nearest to the reference. Each is filled in place: a local one copied in would be read
/// back wide right after its narrow fields were written, which stalls the store buffer.
void addNearestRepresentatives(const AnalyticIkLanes& lanes, const BranchRepresentatives& reps,
                               IkSolutions& out, FirstOfLane& first_of_lane) {
  for (int b = 0; b < kIkBranches; ++b) {
    const int lane = laneOfBranch(b);
    const auto l = static_cast<size_t>(lane);
    if ((lanes.valid >> lane & 1) == 0) continue;
    first_of_lane[l] = out.size();
    IkSolution& sol = out.emplace_back();
    for (size_t j = 0; j < static_cast<size_t>(kDof); ++j) {
      sol.q[static_cast<Eigen::Index>(j)] = reps.joint[j].value[0][l];
    }
    sol.branch = branchFromIndex(b);
    sol.within_limits = (reps.inside >> lane & 1) != 0;
    sol.singularity = {lanes.wrist[l], lanes.shoulder, lanes.elbow[l]};
  }
}

/// Copies of `out[base]` with the joints `multi[0..m)` set to every other combination of their
/// representatives (a mixed-radix count that skips the all-first one, already listed). False
/// when the solutions ran out of room.
bool addCombinations(const BranchRepresentatives& reps, size_t l, size_t base,
                     const std::array<size_t, kDof>& multi, size_t m, IkSolutions& out) {
  if (m == 1) {  // the usual case (one joint wider than a turn): no counting
    const size_t j = multi[0];
    for (size_t k = 1; k < static_cast<size_t>(reps.joint[j].count[l]); ++k) {
      if (out.full()) return false;
      out.emplace_back(out[base]).q[static_cast<Eigen::Index>(j)] = reps.joint[j].value[k][l];
    }
    return true;
  }
  std::array<int, kDof> pick{};
  while (true) {
    size_t i = 0;
    for (; i < m; ++i) {
      if (++pick[i] < reps.joint[multi[i]].count[l]) break;
      pick[i] = 0;
    }
    if (i == m) return true;
    if (out.full()) return false;
    IkSolution& sol = out.emplace_back(out[base]);
    for (size_t k = 0; k < m; ++k) {
      sol.q[static_cast<Eigen::Index>(multi[k])] =
          reps.joint[multi[k]].value[static_cast<size_t>(pick[k])][l];
    }
  }
}

/// Second pass: the other 2 pi representatives of every branch that has several.
void addOtherRepresentatives(const BranchRepresentatives& reps, const FirstOfLane& first_of_lane,
                             IkResult& out) {
  for (int b = 0; b < kIkBranches && reps.several != 0; ++b) {
    const int lane = laneOfBranch(b);
    const auto l = static_cast<size_t>(lane);
    if ((reps.several >> lane & 1) == 0) continue;
    std::array<size_t, kDof> multi{};
    size_t m = 0;
    for (size_t j = 0; j < static_cast<size_t>(kDof); ++j) {
      if ((reps.joint[j].several >> lane & 1) != 0) multi[m++] = j;
    }
    if (!addCombinations(reps, l, first_of_lane[l], multi, m, out.solutions)) {
      out.diagnostics.truncated = true;
    }
  }
}

/// None within the limits: the solution that leaves them least, and where, for the message.
void recordOutsideLimits(const JointRanges& ranges, IkResult& out) {
  out.diagnostics.failure = IkFailure::OutsideLimits;
  double best_violation = INFINITY;
  for (const IkSolution& sol : out) {
    double violation = 0, worst = 0;
    int worst_joint = -1;
    for (size_t j = 0; j < static_cast<size_t>(kDof); ++j) {
      const double v =
          limitViolation(sol.q[static_cast<Eigen::Index>(j)], ranges[j].lo, ranges[j].hi);
      violation += v;
      if (v > worst) {
        worst = v;
        worst_joint = static_cast<int>(j);
      }
    }
    if (violation < best_violation) {
      best_violation = violation;
      out.diagnostics.limit_joint = worst_joint;
      out.diagnostics.limit_violation = worst;
    }
  }
}

/// Removes the solutions whose forward kinematics misses the pose (what a numerical breakdown
/// on absurd lengths leaves); when none is left the pose is reported unsolvable.
void dropUnverified(const RobotModel& model, const Pose& X_WT, IkResult& out) {
  bool all_verified = true;
  for (const IkSolution& s : out) all_verified = all_verified && reproducesPose(model, s.q, X_WT);
  if (all_verified) return;
  IkSolutions kept;
  for (const IkSolution& s : out) {
    if (reproducesPose(model, s.q, X_WT)) kept.push_back(s);
  }
  out.solutions = kept;
  if (out.solutions.empty()) {
    out.diagnostics.failure = IkFailure::InvalidPose;
    out.diagnostics.invalid_reason = InvalidPoseReason::Unverified;
  }
}

}  // namespace

bool reproducesPose(const RobotModel& model, const JointVector& q, const Pose& X_WT) {
  if (!q.allFinite()) return false;
  const Pose X = forwardKinematics(model, q);
  const double position_tolerance = kIkVerifyPositionTolerance * (1.0 + X_WT.translation().norm());
  if (!((X.translation() - X_WT.translation()).norm() <= position_tolerance)) return false;
  // |R_a - R_b| column by column bounds the rotation angle between them (2 sin(angle / 2)).
  const double rotation_error = (X.linear() - X_WT.linear()).colwise().norm().maxCoeff();
  return rotation_error <= kIkVerifyOrientationTolerance;
}

struct IkSolver::Impl {
  RobotModel model;
  IkOptions options;
  std::optional<AnalyticIk> analytic;
  std::string why_not;
  Pose X_BW, X_TF;
  bool base_is_identity = false, tool_is_identity = false;
  JointRanges ranges;

  Impl(const RobotModel& m, const IkOptions& o) : model(m), options(o) {
    for (int j = 0; j < kDof; ++j)
      ranges[static_cast<size_t>(j)] = detail::jointRange(model.limits(j));
    if (options.force_numeric) {
      why_not = "the numeric solver was requested";
      return;
    }
    // A general chain (URDF) is solved on its DH rows: the same joints, base and tool moved.
    auto dh = closedFormModel(model);
    if (!dh) {
      why_not = dh.error().message;
      return;
    }
    X_BW = dh->baseFrame().inverse(Eigen::Isometry);
    X_TF = dh->toolFrame().inverse(Eigen::Isometry);
    base_is_identity = X_BW.matrix() == Eigen::Matrix4d::Identity();
    tool_is_identity = X_TF.matrix() == Eigen::Matrix4d::Identity();
    auto solver = AnalyticIk::create(*dh);
    if (solver) {
      analytic = *solver;
    } else {
      why_not = solver.error().message;
    }
  }

  bool validate(const Pose& X_WT, IkDiagnostics& out) const {
    if (!X_WT.matrix().allFinite()) {
      out.failure = IkFailure::InvalidPose;
      out.invalid_reason = InvalidPoseReason::NotFinite;
      return false;
    }
    if (!(X_WT.translation().norm() <= kMaxPoseDistance)) {
      out.failure = IkFailure::InvalidPose;
      out.invalid_reason = InvalidPoseReason::TooFar;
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

  /// The 8 raw branches of the flange pose in lanes: straight from the vector kernel for a
  /// regular pose; anything else (singular, out of reach, an oblique wrist) from the general
  /// path, laid out the same way. False (with the failure) when no branch has a solution.
  bool rawBranches(const Pose& X_WT, const JointVector& reference, AnalyticIkLanes& lanes,
                   IkDiagnostics& out) const {
    Pose X_BF = X_WT;
    if (!base_is_identity) X_BF = X_BW * X_BF;
    if (!tool_is_identity) X_BF = X_BF * X_TF;
    const AnalyticIkGeometry& g = analytic->geometry();
    if (solveLanes(g, X_BF, lanes)) return true;
    AnalyticIkSolutions raw;
    if (g.ik_class == AnalyticIkClass::UrWrist) {
      solveUr(g, X_BF, reference, raw);
    } else {
      solveGeneral(g, X_BF, reference, raw);
    }
    if (raw.valid_count == 0) {
      out.failure = raw.failure;
      out.reach_bound = raw.reach_bound;
      out.out_of_reach_by = raw.out_of_reach_by;
      return false;
    }
    solutionsToLanes(raw, lanes);
    return true;
  }

  void solveAnalytic(const Pose& X_WT, const JointVector& reference, IkResult& out) const {
    AnalyticIkLanes lanes;
    if (!rawBranches(X_WT, reference, lanes, out.diagnostics)) return;
    BranchRepresentatives reps;
    findRepresentatives(lanes, ranges, reference, reps);
    FirstOfLane first_of_lane{};
    addNearestRepresentatives(lanes, reps, out.solutions, first_of_lane);
    addOtherRepresentatives(reps, first_of_lane, out);
    if (reps.inside == 0) recordOutsideLimits(ranges, out);
  }

  void solveNumeric(const Pose& X_WT, const JointVector& reference, IkResult& out) const {
    IkDiagnostics& d = out.diagnostics;
    d.analytic = false;
    const double excess = reachExcess(model, X_WT);
    if (excess > 0) {
      d.failure = IkFailure::OutOfReach;
      d.reach_bound = ReachBound::TooFar;
      d.out_of_reach_by = excess;
      return;
    }
    NumericIkOptions no;
    no.max_iterations = options.max_iterations;
    no.max_restarts = 0;
    no.position_tolerance = options.position_tolerance;
    no.orientation_tolerance = options.orientation_tolerance;
    std::mt19937_64 rng(options.seed);
    const auto wanted =
        static_cast<size_t>(std::clamp(options.numeric_solutions, 1, kMaxIkSolutions));
    NumericIkResult best;
    bool have_best = false;
    for (int start = 0; start <= options.max_restarts && out.solutions.size() < wanted; ++start) {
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
      d.iterations += r.iterations;
      d.restarts = start;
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
      IkSolution& sol = out.solutions.emplace_back(IkSolution{});
      sol.q = r.q;
      sol.has_branch = false;
      sol.within_limits = model.withinLimits(r.q);
      sol.singularity = {};
    }
    d.position_error = best.position_error;
    d.orientation_error = best.orientation_error;
    if (out.solutions.empty()) d.failure = IkFailure::NoConvergence;
  }
};

IkSolver::IkSolver(const RobotModel& model, const IkOptions& options)
    : impl_(std::make_unique<Impl>(model, options)) {}
IkSolver::IkSolver(const IkSolver& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
IkSolver& IkSolver::operator=(const IkSolver& other) {
  if (this != &other) *impl_ = *other.impl_;
  return *this;
}
IkSolver::~IkSolver() = default;

bool IkSolver::isAnalytic() const {
  return impl_->analytic.has_value();
}
const char* IkSolver::solverClass() const {
  return impl_->analytic ? analyticIkClassName(impl_->analytic->ikClass()) : "numeric";
}
const std::string& IkSolver::whyNotAnalytic() const {
  return impl_->why_not;
}
const RobotModel& IkSolver::model() const {
  return impl_->model;
}

IkResult IkSolver::solveAll(const Pose& X_WT, const JointVector& reference) const {
  IkResult out;
  out.diagnostics.analytic = isAnalytic();
  if (!impl_->validate(X_WT, out.diagnostics)) return out;
  const JointVector ref = reference.allFinite() ? reference : JointVector::Zero();
  if (impl_->analytic) {
    impl_->solveAnalytic(X_WT, ref, out);
  } else {
    impl_->solveNumeric(X_WT, ref, out);
  }
  dropUnverified(impl_->model, X_WT, out);
  return out;
}

Result<IkSolution> IkSolver::solveNearest(const Pose& X_WT, const JointVector& reference,
                                          const JointVector& weights) const {
  const IkResult result = solveAll(X_WT, reference);
  if (const IkSolution* s = nearestSolution(result, reference, weights)) return *s;
  return fail(result.errorKind(), result.describe());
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
  if (result.empty()) return fail(result.errorKind(), result.describe());
  if (!branch_exists) {
    return fail(ErrorKind::Unreachable,
                fmt::format("branch {} has no solution for this pose", branchLabel(branch)));
  }
  return fail(ErrorKind::Limit,
              fmt::format("the {} solution is outside the joint limits", branchLabel(branch)));
}

}  // namespace pickplace
