// The line planner's last pass: the final law checked against every joint's velocity and
// acceleration limit between the knots as well as at them.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "motion/hermite.hpp"
#include "motion/lin_passes.hpp"
#include "pickplace/motion/cartesian_move.hpp"

namespace pickplace {
namespace {

constexpr double kCheckedFraction = 0.9995;  ///< of each joint limit, after the final check
constexpr int kCheckPoints = 4;              ///< checked points per sample period
constexpr double kRefineChange = 2e-3;       ///< of a limit between neighbouring points: bisect
constexpr int kRefineDepth = 10;             ///< bisections at most (0.25 ms / 1024)
constexpr double kHotFraction = 0.5;         ///< of a limit at an end: check inside the interval
constexpr double kHotChange = 0.05;          ///< of a limit between the ends: check inside

}  // namespace

// The re-timing bounds every joint at the knots
// (kRetimeMargin to spare); between them the interpolant and the time law can ask a little
// more (up to 4.5 % of an acceleration limit was seen). The final law is evaluated at every
// knot from both sides and, in intervals near a limit or changing fast, at kCheckPoints points
// per sample period, bisected where neighbours differ; anything above kCheckedFraction of a limit
// slows the whole line down uniformly: t -> s t divides velocities by s and accelerations by s^2.
void CartesianMove::checkBetweenKnots(const JointVector& v_lim, const JointVector& a_lim,
                                      double sample_period) {
  double worst_v = 0, worst_a = 0;
  const auto record = [&](const JointVector& qd, const JointVector& qdd, double& rv, double& ra) {
    rv = qd.cwiseAbs().cwiseQuotient(v_lim).maxCoeff();
    ra = qdd.cwiseAbs().cwiseQuotient(a_lim).maxCoeff();
    worst_v = std::max(worst_v, rv);
    worst_a = std::max(worst_a, ra);
  };
  // At a knot the interpolant's dq/dsigma and d2q/dsigma2 are the knot's own: only the time
  // law needs evaluating, on either side of the knot.
  const auto atKnot = [&](size_t k, double t, double& rv, double& ra) {
    const ProfileState p = pathAtUnstretched(t);
    const Knot& knot = knots_[k];
    record(knot.dq * p.velocity, knot.dq * p.acceleration + knot.ddq * p.velocity * p.velocity, rv,
           ra);
  };
  // Inside the interval from knot k - 1 to knot k (no search: the interval is known).
  const auto inside = [&](size_t k, double t) {
    const ProfileState p = pathAtUnstretched(t);
    const Knot& a = knots_[k - 1];
    const Knot& b = knots_[k];
    const double h = b.sigma - a.sigma;
    const double u = std::clamp((p.position - a.sigma) / h, 0.0, 1.0);
    const detail::Hermite H = detail::hermiteBetween(a, b, u, detail::kRates);
    const JointVector q1 = H.dp / h, q2 = H.ddp / (h * h);
    double rv = 0, ra = 0;
    record(q1 * p.velocity, q1 * p.acceleration + q2 * p.velocity * p.velocity, rv, ra);
    return std::max(rv, ra);
  };
  const auto knotTime = [&](size_t k) {
    return time_knots_.empty() ? knots_[k].t_nominal : time_knots_[k];
  };
  // Per interval: the value at its start, the left limit at its end (the re-timed path
  // acceleration jumps at the knots) and, when near a limit or changing, points inside.
  const size_t N = knots_.size();
  struct Piece {
    double ta, fa, tb, fb;
    int depth;
  };
  std::vector<Piece> pieces;
  pieces.reserve(2 * kRefineDepth + 2);
  double start_v = 0, start_a = 0;
  atKnot(0, 0, start_v, start_a);
  for (size_t k = 1; k < N; ++k) {
    const double t0 = knotTime(k - 1), t1 = k + 1 == N ? duration_ : knotTime(k);
    double end_v = 0, end_a = 0;
    atKnot(k, t1 - 1e-9 * (t1 - t0), end_v, end_a);
    const bool hot = std::max({start_v, start_a, end_v, end_a}) > kHotFraction ||
                     std::abs(end_v - start_v) > kHotChange ||
                     std::abs(end_a - start_a) > kHotChange;
    if (hot) {
      // kCheckPoints per sample period: the slow ends of a line can leave one interval that
      // lasts many periods.
      const int points = std::max(
          kCheckPoints, static_cast<int>(std::ceil((t1 - t0) / sample_period * kCheckPoints)));
      // Where neighbouring points differ by more than kRefineChange (a steep or spiky demand,
      // next to a singularity), bisect further: a narrow peak is not missed between them.
      double ta = t0, fa = std::max(start_v, start_a);
      for (int j = 1; j <= points; ++j) {
        const double tb = j == points ? t1 : t0 + (t1 - t0) * j / points;
        const double fb = j == points ? std::max(end_v, end_a) : inside(k, tb);
        pieces.clear();
        pieces.push_back({ta, fa, tb, fb, 0});
        while (!pieces.empty()) {
          const Piece piece = pieces.back();
          pieces.pop_back();
          if (std::abs(piece.fb - piece.fa) <= kRefineChange || piece.depth >= kRefineDepth)
            continue;
          const double tm = 0.5 * (piece.ta + piece.tb), fm = inside(k, tm);
          pieces.push_back({piece.ta, piece.fa, tm, fm, piece.depth + 1});
          pieces.push_back({tm, fm, piece.tb, piece.fb, piece.depth + 1});
        }
        ta = tb;
        fa = fb;
      }
    }
    atKnot(k, t1, start_v, start_a);
  }
  const double s =
      std::max({1.0, worst_v / kCheckedFraction, std::sqrt(worst_a / kCheckedFraction)});
  if (s > 1) {
    stretch_ = s;
    if (!detail::slowdownWorthSaying(duration_ * s, duration_)) return;
    warnings_.push_back(fmt::format(
        "lin slowed down uniformly by {:.3f} % ({:.6f} s instead of {:.6f} s) to keep every "
        "joint within its velocity and acceleration limits between the samples",
        (s - 1) * 100, duration_ * s, duration_));
  }
}

}  // namespace pickplace
