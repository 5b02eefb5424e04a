// The line planner's derivatives in sigma: dq/dsigma exactly from the Jacobian (J dq = the
// line's twist per unit sigma, constant in the world frame), d2q/dsigma2 by three-point
// differences of it (second order). Where J is singular, dq falls back to differences of q.
#include <cmath>

#include <Eigen/LU>

#include "motion/lin_passes.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"

namespace pickplace::detail {
namespace {

/// The weights of the derivative at x of the parabola through (x0, x1, x2).
void lagrange(double x, double x0, double x1, double x2, double& d0, double& d1, double& d2) {
  d0 = (2 * x - x1 - x2) / ((x0 - x1) * (x0 - x2));
  d1 = (2 * x - x0 - x2) / ((x1 - x0) * (x1 - x2));
  d2 = (2 * x - x0 - x1) / ((x2 - x0) * (x2 - x1));
}

/// The first of the three knots a difference at knot k uses.
size_t stencilStart(size_t k, size_t N) {
  return k == 0 ? 0 : (k == N - 1 ? N - 3 : k - 1);
}

}  // namespace

Twist lineTwist(const LinLine& line) {
  Vector3 omega = Vector3::Zero();
  if (line.angle > 0) {
    const Eigen::AngleAxisd rel(line.quat_from.conjugate() * line.quat_to);
    omega = line.from.linear() * rel.axis() * rel.angle();
  }
  Twist twist;
  twist << line.p_to - line.p_from, omega;
  return twist;
}

void differentiateKnots(const RobotModel& model, const Twist& twist, LinKnots& knots) {
  const size_t N = knots.size();
  for (size_t k = 0; k < N; ++k) {
    const Jacobian J = jacobian(model, knots[k].q);
    Eigen::PartialPivLU<Eigen::Matrix<double, 6, 6>> lu(J);
    JointVector dq = lu.solve(twist);
    const bool ok = dq.allFinite() && (J * dq - twist).norm() <= 1e-9 * (1 + twist.norm()) &&
                    std::abs(lu.determinant()) > 1e-14;
    if (!ok && N >= 3) {
      const size_t a = stencilStart(k, N);
      double d0, d1, d2;
      lagrange(knots[k].sigma, knots[a].sigma, knots[a + 1].sigma, knots[a + 2].sigma, d0, d1, d2);
      dq = d0 * knots[a].q + d1 * knots[a + 1].q + d2 * knots[a + 2].q;
    } else if (!ok) {
      dq = (knots[N - 1].q - knots[0].q) / (knots[N - 1].sigma - knots[0].sigma);
    }
    knots[k].dq = dq;
  }
  for (size_t k = 0; k < N; ++k) {
    if (N < 3) {
      knots[k].ddq = (knots[N - 1].dq - knots[0].dq) / (knots[N - 1].sigma - knots[0].sigma);
      continue;
    }
    const size_t a = stencilStart(k, N);
    double d0, d1, d2;
    lagrange(knots[k].sigma, knots[a].sigma, knots[a + 1].sigma, knots[a + 2].sigma, d0, d1, d2);
    knots[k].ddq = d0 * knots[a].dq + d1 * knots[a + 1].dq + d2 * knots[a + 2].dq;
  }
}

}  // namespace pickplace::detail
