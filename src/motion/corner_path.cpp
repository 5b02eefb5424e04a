// Polylines with rounded corners (corner_path.hpp).
#include "pickplace/motion/corner_path.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace pickplace {
namespace {

/// A corner whose directions differ by less than this (in |d_in - d_out|) is straight.
constexpr double kStraight = 1e-9;
/// Samples of a blend for its largest curvature.
constexpr int kCurvatureSamples = 32;

double binomial(int n, int k) {
  double r = 1;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

/// Power coefficients of the quintic Bezier curve with these control points.
std::array<JointVector, 6> powerCoefficients(const std::array<JointVector, 6>& b) {
  std::array<JointVector, 6> c;
  for (int m = 0; m <= 5; ++m) {
    JointVector sum = JointVector::Zero();
    for (int i = 0; i <= m; ++i)
      sum += ((m - i) % 2 == 0 ? 1.0 : -1.0) * binomial(m, i) * b[static_cast<size_t>(i)];
    c[static_cast<size_t>(m)] = binomial(5, m) * sum;
  }
  return c;
}

/// q and its derivatives in s on a blend piece.
CurvePoint blendAt(const CornerPiece& p, double s) {
  const double L = p.s1 - p.s0;
  const double u = std::clamp((s - p.s0) / L, 0.0, 1.0);
  CurvePoint out;
  // Horner for q and its third u-derivative; the first two as CornerPath::slopeAt has them.
  for (int m = 5; m >= 0; --m) {
    const auto k = static_cast<size_t>(m);
    out.q = out.q * u + p.c[k];
    if (m >= 3) out.dddq = out.dddq * u + m * (m - 1) * (m - 2) * p.c[k];
  }
  CornerPath::slopeAt(p, s, out.dq, out.ddq);
  out.dddq /= L * L * L;
  return out;
}

double curvatureOf(const CurvePoint& p) {
  const double v2 = p.dq.squaredNorm();
  if (!(v2 > 0)) return INFINITY;
  const double cross2 = std::max(0.0, v2 * p.ddq.squaredNorm() - std::pow(p.dq.dot(p.ddq), 2));
  return std::sqrt(cross2) / (v2 * std::sqrt(v2));
}

}  // namespace

Result<CornerPath> CornerPath::create(const std::vector<JointVector>& w,
                                      const std::vector<double>& blend) {
  const size_t n = w.size();
  if (n < 2) return fail("a rounded path needs at least two waypoints");
  if (blend.size() != n)
    return fail(fmt::format("a rounded path of {} waypoints needs {} blend lengths, got {}", n, n,
                            blend.size()));
  for (size_t k = 0; k < n; ++k) {
    if (!w[k].allFinite()) return fail(fmt::format("waypoint {} is not finite", k + 1));
    if (!(blend[k] >= 0) || !std::isfinite(blend[k]))
      return fail(
          fmt::format("the blend length at waypoint {} must be >= 0, got {}", k + 1, blend[k]));
  }
  const auto inner = [&](size_t k) { return k > 0 && k + 1 < n ? blend[k] : 0.0; };
  std::vector<JointVector> dir(n - 1);
  std::vector<double> len(n - 1);
  for (size_t k = 0; k + 1 < n; ++k) {
    len[k] = (w[k + 1] - w[k]).norm();
    if (!(len[k] > 0)) return fail(fmt::format("segment {} of the path has zero length", k + 1));
    dir[k] = (w[k + 1] - w[k]) / len[k];
    if (inner(k) + inner(k + 1) > len[k] * (1 + 1e-12))
      return fail(
          fmt::format("the blends at waypoints {} and {} overlap on their segment", k + 1, k + 2));
  }
  CornerPath path;
  path.start_ = w.front();
  path.end_ = w.back();
  double s = 0;
  for (size_t k = 0; k + 1 < n; ++k) {
    // The straight part of segment k, between the blends at its ends.
    const double line = len[k] - inner(k) - inner(k + 1);
    if (line > 1e-12 * len[k]) {
      CornerPiece p;
      p.s0 = s;
      p.s1 = s + line;
      p.a = w[k] + dir[k] * inner(k);
      p.d = dir[k];
      p.speed_bound = dir[k].cwiseAbs();
      path.pieces_.push_back(p);
      s = p.s1;
    }
    if (k + 2 >= n) break;
    const double l = inner(k + 1);
    const JointVector& d_in = dir[k];
    const JointVector& d_out = dir[k + 1];
    if (l == 0) {
      if ((d_in - d_out).norm() > kStraight)
        return fail(fmt::format("the path turns at waypoint {} without a blend", k + 2));
      continue;
    }
    const JointVector& c = w[k + 1];
    CornerPiece p;
    p.corner = static_cast<int>(k + 1);
    p.s0 = s;
    p.s1 = s + 2.5 * l;
    p.c = powerCoefficients(
        {c - l * d_in, c - 0.5 * l * d_in, c, c, c + 0.5 * l * d_out, c + l * d_out});
    p.speed_bound = d_in.cwiseAbs().cwiseMax(d_out.cwiseAbs());
    for (int i = 0; i <= kCurvatureSamples; ++i)
      p.curvature = std::max(p.curvature,
                             curvatureOf(blendAt(p, p.s0 + (p.s1 - p.s0) * i / kCurvatureSamples)));
    if (!std::isfinite(p.curvature))
      return fail(fmt::format("the path turns back on itself at waypoint {}", k + 2));
    path.pieces_.push_back(p);
    s = p.s1;
  }
  return path;
}

size_t CornerPath::pieceAt(double s) const {
  const auto it = std::upper_bound(pieces_.begin(), pieces_.end(), s,
                                   [](double v, const CornerPiece& p) { return v < p.s1; });
  return std::min(static_cast<size_t>(std::distance(pieces_.begin(), it)), pieces_.size() - 1);
}

void CornerPath::slopeAt(const CornerPiece& p, double s, JointVector& dq, JointVector& ddq) {
  if (p.corner < 0) {
    dq = p.d;
    ddq.setZero();
    return;
  }
  // Horner for the first two u-derivatives (blendAt takes them from here).
  const double L = p.s1 - p.s0;
  const double u = std::clamp((s - p.s0) / L, 0.0, 1.0);
  dq.setZero();
  ddq.setZero();
  for (int m = 5; m >= 1; --m) {
    const auto k = static_cast<size_t>(m);
    dq = dq * u + m * p.c[k];
    if (m >= 2) ddq = ddq * u + m * (m - 1) * p.c[k];
  }
  dq /= L;
  ddq /= L * L;
}

CurvePoint CornerPath::at(double s) const {
  s = std::clamp(s, 0.0, length());
  const CornerPiece& p = pieces_[pieceAt(s)];
  if (p.corner >= 0) return blendAt(p, s);
  CurvePoint out;
  out.q = p.a + p.d * (s - p.s0);
  out.dq = p.d;
  return out;
}

}  // namespace pickplace
