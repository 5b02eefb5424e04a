// The line planner's re-timing. First the joint velocity and acceleration at the knots under
// the nominal timing; where some joint is over, sigma is re-timed: forward/backward passes over
// the knots in x = sigma_dot^2 with piecewise constant path acceleration u, under every joint's
// limits and the TCP limits (TOPP-RA style controllable sets).
#include <algorithm>
#include <array>
#include <cmath>

#include "motion/lin_passes.hpp"

namespace pickplace::detail {
namespace {

constexpr double kRetimeMargin = 0.995;    ///< of each joint limit used by the re-timing
constexpr double kSlowestFraction = 1e-4;  ///< of the nominal speed: slower is "singular"

/// One u-interval [alpha + beta x, gamma + delta x] of the path acceleration u at x = sdot^2.
struct Band {
  double alpha, beta, gamma, delta;
};
/// Per knot: the band of every joint's acceleration limit and the TCP's.
using KnotBands = std::array<Band, kDof + 1>;

/// The constraints at every knot: the bands of u, the largest x, and x of the nominal timing.
struct Constraints {
  std::vector<KnotBands> bands;
  std::vector<double> x_max, nominal_x;
};

Constraints constraints(const LinKnots& knots, const NominalTiming& timing, const JointVector& vmax,
                        const JointVector& amax) {
  const size_t N = knots.size();
  const double v_s = timing.path.max_velocity, a_s = timing.path.max_acceleration;
  Constraints c;
  c.bands.resize(N);
  c.x_max.resize(N);
  c.nominal_x.resize(N);
  for (size_t k = 0; k < N; ++k) {
    double xm = v_s * v_s;
    auto& b = c.bands[k];
    b[kDof] = {-a_s, 0, a_s, 0};
    for (int i = 0; i < kDof; ++i) {
      const double d = knots[k].dq[i], dd = knots[k].ddq[i];
      if (std::abs(d) > 1e-12) {
        xm = std::min(xm, (vmax[i] / d) * (vmax[i] / d));
        // |d u + dd x| <= A  ->  u in [(-A - dd x) / d, (A - dd x) / d] (ordered by sign of d)
        if (d > 0)
          b[static_cast<size_t>(i)] = {-amax[i] / d, -dd / d, amax[i] / d, -dd / d};
        else
          b[static_cast<size_t>(i)] = {amax[i] / d, -dd / d, -amax[i] / d, -dd / d};
      } else {
        if (std::abs(dd) > 0) xm = std::min(xm, amax[i] / std::abs(dd));
        b[static_cast<size_t>(i)] = {-INFINITY, 0, INFINITY, 0};
      }
    }
    // Largest x at which the u bands still intersect.
    for (const Band& lo : b)
      for (const Band& hi : b) {
        const double slope = lo.beta - hi.delta;
        if (slope > 0 && std::isfinite(lo.alpha) && std::isfinite(hi.gamma))
          xm = std::min(xm, std::max(0.0, (hi.gamma - lo.alpha) / slope));
      }
    // Never faster than the nominal profile: the line slows down where it must, and follows
    // the nominal speed elsewhere.
    c.nominal_x[k] = std::pow(timing.profile.at(knots[k].t_nominal).velocity, 2);
    if (k > 0 && k + 1 < N) xm = std::min(xm, c.nominal_x[k]);
    c.x_max[k] = xm;
  }
  return c;
}

/// Backward pass: the largest x at each knot from which the end can still be reached at rest;
/// the path acceleration may have to be positive (a joint's d2q/dsigma2 term) or negative.
std::vector<double> backwardPass(const LinKnots& knots, const Constraints& c) {
  const size_t N = knots.size();
  std::vector<double> xb(N);
  xb[N - 1] = 0;
  for (size_t k = N - 1; k-- > 0;) {
    const double D = knots[k + 1].sigma - knots[k].sigma;
    double u = -INFINITY;
    for (const Band& b : c.bands[k + 1]) u = std::max(u, b.alpha + b.beta * xb[k + 1]);
    for (const Band& b : c.bands[k]) {
      const double f = 1 + 2 * D * b.beta;
      if (f > 0 && std::isfinite(b.alpha)) u = std::max(u, (b.alpha + b.beta * xb[k + 1]) / f);
    }
    xb[k] = std::clamp(xb[k + 1] - 2 * D * u, 0.0, c.x_max[k]);
  }
  return xb;
}

/// Forward pass: the fastest acceleration that stays within the controllable bound xb.
std::vector<double> forwardPass(const LinKnots& knots, const Constraints& c,
                                const std::vector<double>& xb) {
  const size_t N = knots.size();
  std::vector<double> x(N);
  x[0] = 0;
  for (size_t k = 0; k + 1 < N; ++k) {
    const double D = knots[k + 1].sigma - knots[k].sigma;
    double u = INFINITY;
    for (const Band& b : c.bands[k]) u = std::min(u, b.gamma + b.delta * x[k]);
    for (const Band& b : c.bands[k + 1]) {
      const double f = 1 - 2 * D * b.delta;
      if (f > 0 && std::isfinite(b.gamma)) u = std::min(u, (b.gamma + b.delta * x[k]) / f);
    }
    x[k + 1] = std::clamp(x[k] + 2 * D * u, 0.0, xb[k + 1]);
  }
  x[0] = 0;
  return x;
}

}  // namespace

bool overLimitsAtNominal(const LinKnots& knots, const Profile& nominal, const JointVector& vmax,
                         const JointVector& amax) {
  for (const LinKnot& knot : knots) {
    const ProfileState s = nominal.at(knot.t_nominal);
    const JointVector qd = knot.dq * s.velocity;
    const JointVector qdd = knot.dq * s.acceleration + knot.ddq * s.velocity * s.velocity;
    for (int i = 0; i < kDof; ++i)
      if (std::abs(qd[i]) > vmax[i] * kRetimeMargin || std::abs(qdd[i]) > amax[i] * kRetimeMargin)
        return true;
  }
  return false;
}

Result<Retiming> retime(const LinKnots& knots, const NominalTiming& timing,
                        const JointVector& v_max, const JointVector& a_max,
                        const LinFailure& failure) {
  const JointVector vmax = v_max * kRetimeMargin, amax = a_max * kRetimeMargin;
  const size_t N = knots.size();
  Constraints c = constraints(knots, timing, vmax, amax);
  const std::vector<double> x = forwardPass(knots, c, backwardPass(knots, c));
  // Times from the piecewise constant path acceleration.
  Retiming out;
  out.time_knots.assign(N, 0.0);
  out.rate_knots.assign(N, 0.0);
  out.follows_nominal.assign(N, 0);
  std::vector<double>& nominal_x = c.nominal_x;
  nominal_x[0] = nominal_x[N - 1] = 0;
  const double a_s = timing.path.max_acceleration;
  double slowest = INFINITY, slow_from = 1, slow_to = 0;
  for (size_t k = 0; k < N; ++k) {
    out.rate_knots[k] = std::sqrt(std::max(0.0, x[k]));
    if (k > 0) {
      const double D = knots[k].sigma - knots[k - 1].sigma;
      const double r_sum = out.rate_knots[k] + out.rate_knots[k - 1];
      double dt = r_sum > 0 ? 2 * D / r_sum : 2 * std::sqrt(D / a_s);
      const bool nominal =
          x[k - 1] >= nominal_x[k - 1] * (1 - 1e-9) && x[k] >= nominal_x[k] * (1 - 1e-9);
      out.follows_nominal[k - 1] = nominal ? 1 : 0;
      if (nominal) dt = knots[k].t_nominal - knots[k - 1].t_nominal;
      out.time_knots[k] = out.time_knots[k - 1] + dt;
    }
    if (k > 0 && k + 1 < N) {
      if (x[k] < nominal_x[k] * (1 - 1e-6)) {
        slow_from = std::min(slow_from, knots[k].sigma);
        slow_to = std::max(slow_to, knots[k].sigma);
      }
      if (nominal_x[k] > 0) slowest = std::min(slowest, std::sqrt(x[k] / nominal_x[k]));
    }
  }
  if (slowest < kSlowestFraction) {
    size_t worst = 1;
    double worst_ratio = INFINITY;
    for (size_t k = 1; k + 1 < N; ++k)
      if (nominal_x[k] > 0 && x[k] / nominal_x[k] < worst_ratio)
        worst_ratio = x[k] / nominal_x[k], worst = k;
    return failure.at(knots[worst].sigma,
                      "passes too close to a singularity: the joint limits would need the TCP "
                      "slower than 1e-4 of its speed",
                      ErrorKind::Singularity);
  }
  out.duration = out.time_knots.back();
  if (slow_to < slow_from) slow_from = 0, slow_to = 1;
  out.slow_from = slow_from;
  out.slow_to = slow_to;
  return out;
}

}  // namespace pickplace::detail
