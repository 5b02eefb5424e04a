// A rounded path timed by TOPP-RA (path_move.hpp).
#include "pickplace/motion/path_move.hpp"

#include <algorithm>
#include <cmath>

namespace pickplace {
namespace {

constexpr double kMargin = 0.998;      ///< of each limit the parameterisation keeps
constexpr int kLineSteps = 200;        ///< a straight piece: at most length / this apart
constexpr double kTurnPerStep = 0.05;  ///< rad the tangent turns at most between grid points
constexpr int kBlendSteps = 12;        ///< at least this many intervals a blend
constexpr int kCheckPerInterval = 8;   ///< points checked inside each interval
constexpr int kRefinements = 4;        ///< rounds of halving the intervals found over a limit

/// The largest fraction of a velocity and of an acceleration limit inside interval k. On a
/// straight piece (dq/ds = d constant, d2q/ds2 zero) qd = d sdot and qdd = d sddot, with sdot
/// linear and sddot constant inside the interval (TOPP-RA's constant path acceleration): the
/// peaks are at its ends, given by the timing's own sdot there and its sddot, without evaluating
/// the path. Inside a blend the interval is evaluated at kCheckPerInterval + 1 points.
std::pair<double, double> intervalPeak(const PathMove& move, size_t k, const CornerPiece& piece,
                                       const JointVector& v, const JointVector& a) {
  const PathTiming& timing = move.timing();
  if (piece.corner < 0) {
    const double rate = std::max(timing.rates()[k], timing.rates()[k + 1]);
    const double over_v = (piece.d.cwiseAbs().array() / v.array()).maxCoeff() * rate;
    const double over_a =
        (piece.d.cwiseAbs().array() / a.array()).maxCoeff() * std::abs(timing.accelerations()[k]);
    return {over_v, over_a};
  }
  const std::vector<double>& t = timing.times();
  double over_v = 0, over_a = 0;
  for (int i = 0; i <= kCheckPerInterval; ++i) {
    JointVector qd, qdd;
    move.rateAt(t[k] + (t[k + 1] - t[k]) * i / kCheckPerInterval, qd, qdd);
    over_v = std::max(over_v, (qd.cwiseAbs().array() / v.array()).maxCoeff());
    over_a = std::max(over_a, (qdd.cwiseAbs().array() / a.array()).maxCoeff());
  }
  return {over_v, over_a};
}

}  // namespace

std::vector<double> pathGrid(const CornerPath& path) {
  const double total = path.length();
  const double line_step = total / kLineSteps;
  std::vector<double> s{0.0};
  for (const CornerPiece& p : path.pieces()) {
    const double len = p.s1 - p.s0;
    double step = line_step;
    if (p.corner >= 0) {
      // The tangent turns by about curvature * |dq/ds| * ds per step; |dq/ds| <= 1 on a blend.
      step = std::min({step, len / kBlendSteps, kTurnPerStep / std::max(p.curvature, 1e-12)});
    }
    const int n = std::max(1, static_cast<int>(std::ceil(len / step - 1e-9)));
    for (int i = 1; i <= n; ++i) s.push_back(i == n ? p.s1 : p.s0 + len * i / n);
  }
  return s;
}

Result<PathMove> PathMove::create(std::shared_ptr<const CornerPath> path,
                                  const JointVector& max_velocity,
                                  const JointVector& max_acceleration) {
  PathLimits limits;
  limits.max_velocity = max_velocity * kMargin;
  limits.max_acceleration = max_acceleration * kMargin;
  PathMove move;
  move.path_ = std::move(path);
  std::vector<double> grid_s = pathGrid(*move.path_);
  double over_v = 0, over_a = 0;
  for (int round = 0;; ++round) {
    GridPath grid;
    grid.s = grid_s;
    for (double s : grid.s) {
      const CurvePoint p = move.path_->at(s);
      grid.q.push_back(p.q);
      grid.dq.push_back(p.dq);
      grid.ddq.push_back(p.ddq);
    }
    PICKPLACE_TRY(move.timing_, parameterizePath(grid, limits));
    // Between the grid points the joints follow the geometry: where some joint goes over a
    // limit inside an interval, that interval is halved and the path parameterised again.
    over_v = over_a = 0;
    std::vector<double> refined{grid_s.front()};
    const std::vector<CornerPiece>& pieces = move.path_->pieces();
    for (size_t k = 0; k + 1 < grid_s.size(); ++k) {
      // Every interval lies in one piece: the grid has every piece boundary.
      const CornerPiece& piece = pieces[move.path_->pieceAt(0.5 * (grid_s[k] + grid_s[k + 1]))];
      const auto [v, a] = intervalPeak(move, k, piece, max_velocity, max_acceleration);
      over_v = std::max(over_v, v);
      over_a = std::max(over_a, a);
      if (v > 1 || a > 1) refined.push_back(0.5 * (grid_s[k] + grid_s[k + 1]));
      refined.push_back(grid_s[k + 1]);
    }
    if (refined.size() == grid_s.size() || round == kRefinements) break;
    grid_s = std::move(refined);
  }
  // What is left over after the rounds: the whole timing slowed by the factor that brings it
  // back within the limits.
  move.slowdown_ = std::max({1.0, over_v, std::sqrt(over_a)});
  if (move.slowdown_ > 1) move.slowdown_ *= 1 + 1e-9;
  return move;
}

void PathMove::rateAt(double t, JointVector& qd, JointVector& qdd) const {
  if (!(t > 0) || t >= duration()) {
    qd.setZero();
    qdd.setZero();
    return;
  }
  const ProfileState s = timing_.pathAt(t / slowdown_);
  const double v = s.velocity / slowdown_, a = s.acceleration / (slowdown_ * slowdown_);
  const double at_s = std::clamp(s.position, 0.0, path_->length());  // as CornerPath::at
  JointVector dq, ddq;
  CornerPath::slopeAt(path_->pieces()[path_->pieceAt(at_s)], at_s, dq, ddq);
  qd = dq * v;
  qdd = dq * a + ddq * v * v;
}

JointState PathMove::at(double t) const {
  JointState out;
  if (!(t > 0)) {
    out.q = path_->start();
    return out;
  }
  if (t >= duration()) {
    out.q = path_->end();
    return out;
  }
  const ProfileState s = timing_.pathAt(t / slowdown_);
  const double v = s.velocity / slowdown_, a = s.acceleration / (slowdown_ * slowdown_);
  const CurvePoint p = path_->at(s.position);
  out.q = p.q;
  out.qd = p.dq * v;
  out.qdd = p.dq * a + p.ddq * v * v;
  out.qddd = p.dddq * v * v * v + 3 * p.ddq * v * a;
  return out;
}

}  // namespace pickplace
