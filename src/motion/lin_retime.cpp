// The line planner's re-timing. First the joint velocity and acceleration at the knots under
// the nominal timing; where some joint is over, sigma is re-timed by time-optimal path
// parameterisation (motion/path_parameterization.hpp, TOPP-RA) over the knots under every
// joint's limits, the TCP limits and, as a cap, the nominal speed.
#include <algorithm>
#include <cmath>

#include "motion/lin_passes.hpp"
#include "pickplace/motion/path_parameterization.hpp"

namespace pickplace::detail {
namespace {

constexpr double kRetimeMargin = 0.999;    ///< of each joint limit used by the re-timing
constexpr double kSlowestFraction = 1e-4;  ///< of the nominal speed: slower is "singular"

/// sigma_dot^2 of the nominal profile at each knot: the re-timed line is never faster than
/// the nominal one (it slows down where it must and follows the nominal law elsewhere, its
/// jerk included for an scurve). The ends are the rest-to-rest boundary.
std::vector<double> nominalCap(const LinKnots& knots, const NominalTiming& timing) {
  std::vector<double> cap(knots.size(), INFINITY);
  for (size_t k = 1; k + 1 < knots.size(); ++k)
    cap[k] = std::pow(timing.profile.at(knots[k].t_nominal).velocity, 2);
  return cap;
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
  const size_t N = knots.size();
  GridPath path;
  path.s.reserve(N);
  path.q.reserve(N);
  path.dq.reserve(N);
  path.ddq.reserve(N);
  for (const LinKnot& k : knots) {
    path.s.push_back(k.sigma);
    path.q.push_back(k.q);
    path.dq.push_back(k.dq);
    path.ddq.push_back(k.ddq);
  }
  PathLimits limits;
  limits.max_velocity = v_max * kRetimeMargin;
  limits.max_acceleration = a_max * kRetimeMargin;
  limits.max_path_velocity = timing.path.max_velocity;
  limits.max_path_acceleration = timing.path.max_acceleration;
  limits.max_x = nominalCap(knots, timing);
  auto topp = parameterizePath(path, limits);
  if (!topp) return failure.at(0, topp.error().message, ErrorKind::Singularity);
  std::vector<double> x(N);
  for (size_t k = 0; k < N; ++k) x[k] = topp->rates()[k] * topp->rates()[k];
  std::vector<double> nominal_x = std::move(limits.max_x);
  // Times from the piecewise constant path acceleration.
  Retiming out;
  out.time_knots.assign(N, 0.0);
  out.rate_knots.assign(N, 0.0);
  out.follows_nominal.assign(N, 0);
  nominal_x[0] = nominal_x[N - 1] = 0;
  // An interval follows the nominal law where the re-timing reached its speed at both ends and
  // the nominal law keeps the limits there (its own path acceleration, not the interval's
  // mean, which is what the re-timing held to them: an scurve's strays over an interval).
  std::vector<unsigned char> nominal_ok(N);
  for (size_t k = 0; k < N; ++k) {
    const ProfileState p = timing.profile.at(knots[k].t_nominal);
    const JointVector qd = knots[k].dq * p.velocity;
    const JointVector qdd = knots[k].dq * p.acceleration + knots[k].ddq * p.velocity * p.velocity;
    nominal_ok[k] = (qd.cwiseAbs().array() <= limits.max_velocity.array()).all() &&
                    (qdd.cwiseAbs().array() <= limits.max_acceleration.array()).all();
  }
  const double a_s = timing.path.max_acceleration;
  double slowest = INFINITY, slow_from = 1, slow_to = 0;
  for (size_t k = 0; k < N; ++k) {
    out.rate_knots[k] = std::sqrt(std::max(0.0, x[k]));
    if (k > 0) {
      const double D = knots[k].sigma - knots[k - 1].sigma;
      const double r_sum = out.rate_knots[k] + out.rate_knots[k - 1];
      double dt = r_sum > 0 ? 2 * D / r_sum : 2 * std::sqrt(D / a_s);
      const bool nominal = x[k - 1] >= nominal_x[k - 1] * (1 - 1e-9) &&
                           x[k] >= nominal_x[k] * (1 - 1e-9) && nominal_ok[k - 1] && nominal_ok[k];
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
  out.bindings = topp->bindingSpans();
  return out;
}

}  // namespace pickplace::detail
