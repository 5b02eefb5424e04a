#include "pickplace/kinematics/numeric_ik.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"

namespace pickplace {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

/// Pose error in the world: [p_target - p; rotation vector of R_target R^T].
Vector6 poseError(const Pose& X_target, const Pose& X) {
  Vector6 e;
  e.head<3>() = X_target.translation() - X.translation();
  const Eigen::AngleAxisd aa(Rotation(X_target.linear() * X.linear().transpose()));
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

double cost(const Vector6& e, bool position_only) {
  return position_only ? e.head<3>().squaredNorm() : e.squaredNorm();
}

}  // namespace

JointVector projectToLimits(const RobotModel& model, const JointVector& q) {
  JointVector out = q;
  for (int i = 0; i < kDof; ++i) {
    const JointLimits& lim = model.limits(i);
    double v = out[i];
    if (!std::isfinite(v)) v = 0.5 * (lim.min + lim.max);
    if (v > lim.max) v -= 2 * kPi * std::ceil((v - lim.max) / (2 * kPi));
    if (v < lim.min) v += 2 * kPi * std::ceil((lim.min - v) / (2 * kPi));
    out[i] = std::clamp(v, lim.min, lim.max);
  }
  return out;
}

namespace {

/// Joint values moved by multiples of 2 pi into the limits where that is possible (no clamp).
JointVector wrapIntoLimits(const RobotModel& model, const JointVector& q) {
  JointVector out = q;
  for (int i = 0; i < kDof; ++i) {
    const JointLimits& lim = model.limits(i);
    out[i] = std::remainder(q[i], 2 * kPi);
    while (out[i] < lim.min && out[i] + 2 * kPi <= lim.max + 1e-12) out[i] += 2 * kPi;
    while (out[i] > lim.max && out[i] - 2 * kPi >= lim.min - 1e-12) out[i] -= 2 * kPi;
  }
  return out;
}

/// One run. Without limits (respect_limits false) the run is free, and its answer counts only
/// when its 2 pi representatives fall within the limits: from a random start this finds
/// solutions that lie against a limit, where the projected run tends to stall.
NumericIkResult solveOnce(const RobotModel& model, const Pose& X_WT, const JointVector& start,
                          const NumericIkOptions& options, bool respect_limits) {
  NumericIkResult result;
  const bool position_only = options.position_only;
  const auto project = [&](const JointVector& v) {
    return respect_limits ? projectToLimits(model, v) : JointVector(v);
  };
  JointVector q = project(start);
  LinkFrames frames;
  computeLinkFrames(model, q, frames);
  Vector6 e = poseError(X_WT, frames.tcp());
  double c = cost(e, position_only);
  double lambda = 1e-3;
  const double lambda_min = position_only ? 1e-9 : 1e-12;
  for (int it = 0; it < options.max_iterations; ++it) {
    if (e.head<3>().norm() <= options.position_tolerance &&
        (position_only || e.tail<3>().norm() <= options.orientation_tolerance)) {
      result.success = true;
      break;
    }
    ++result.iterations;
    Jacobian J = jacobian(frames);
    if (position_only) {
      J.bottomRows<3>().setZero();
      e.tail<3>().setZero();
    }
    // Joints at a limit that the step would push further out are held (an active set): a
    // clamped step would otherwise stall against the limit.
    std::array<bool, kDof> held{};
    bool improved = false;
    while (lambda < 1e10) {
      JointVector dq = JointVector::Zero();
      for (int pass = 0; pass <= kDof; ++pass) {
        Jacobian Jf = J;
        for (int i = 0; i < kDof; ++i) {
          if (held[static_cast<size_t>(i)]) Jf.col(i).setZero();
        }
        const Matrix6 A = Jf.transpose() * Jf;
        Matrix6 Ad = A;
        Ad.diagonal().array() += lambda * (1.0 + A.diagonal().array());
        dq = Ad.ldlt().solve(Jf.transpose() * e);
        bool changed = false;
        for (int i = 0; i < kDof; ++i) {
          const JointLimits& lim = model.limits(i);
          const auto k = static_cast<size_t>(i);
          if (!respect_limits || held[k] || lim.max - lim.min >= 2 * kPi) continue;
          if ((q[i] <= lim.min + 1e-12 && dq[i] < 0) || (q[i] >= lim.max - 1e-12 && dq[i] > 0)) {
            held[k] = true;
            changed = true;
          }
        }
        if (!changed) break;
      }
      const JointVector q_new = project(q + dq);
      LinkFrames frames_new;
      computeLinkFrames(model, q_new, frames_new);
      const Vector6 e_new = poseError(X_WT, frames_new.tcp());
      const double c_new = cost(e_new, position_only);
      if (c_new < c) {
        q = q_new;
        frames = frames_new;
        e = e_new;
        c = c_new;
        lambda = std::max(lambda * 0.1, lambda_min);
        improved = true;
        break;
      }
      lambda *= 10;
    }
    if (!improved) break;  // stuck in a local minimum or against a limit
  }
  if (!result.success && e.head<3>().norm() <= options.position_tolerance &&
      (position_only || e.tail<3>().norm() <= options.orientation_tolerance)) {
    result.success = true;
  }
  if (!respect_limits) {
    q = wrapIntoLimits(model, q);
    if (!model.withinLimits(q)) {
      result.success = false;
      q = projectToLimits(model, q);
      computeLinkFrames(model, q, frames);
      e = poseError(X_WT, frames.tcp());
    }
  }
  result.q = q;
  result.position_error = e.head<3>().norm();
  result.orientation_error =
      position_only ? 0.0 : rotationAngleBetween(X_WT.linear(), frames.tcp().linear());
  return result;
}

}  // namespace

NumericIkResult solveNumericIkOnce(const RobotModel& model, const Pose& X_WT,
                                   const JointVector& start, const NumericIkOptions& options) {
  return solveOnce(model, X_WT, start, options, !options.free_of_limits);
}

NumericIkResult solveNumericIk(const RobotModel& model, const Pose& X_WT, const JointVector& seed,
                               const NumericIkOptions& options) {
  NumericIkResult best = solveNumericIkOnce(model, X_WT, seed, options);
  int iterations = best.iterations;
  if (best.success) return best;
  std::mt19937_64 rng(options.seed);
  int used = 0;
  for (int restart = 1; restart <= options.max_restarts; ++restart) {
    used = restart;
    JointVector start;
    for (int i = 0; i < kDof; ++i) {
      const JointLimits& lim = model.limits(i);
      std::uniform_real_distribution<double> u(std::max(lim.min, -kPi), std::min(lim.max, kPi));
      start[i] = u(rng);
    }
    // Every other restart runs free of the limits (see solveOnce).
    NumericIkResult attempt = solveOnce(model, X_WT, start, options, restart % 2 == 0);
    iterations += attempt.iterations;
    const auto score = [](const NumericIkResult& r) {
      return r.position_error + 0.1 * r.orientation_error;
    };
    if (attempt.success || score(attempt) < score(best)) best = attempt;
    if (attempt.success) break;
  }
  best.iterations = iterations;
  best.restarts = used;
  return best;
}

double reachExcess(const RobotModel& model, const Pose& X_WT) {
  const double bound = model.toolFrame().translation().norm() + model.reachBound();
  const Vector3 p_B = model.baseFrame().inverse() * X_WT.translation();
  return p_B.norm() - bound;
}

}  // namespace pickplace
