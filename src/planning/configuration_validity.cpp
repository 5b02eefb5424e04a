// The continuous checks: conservative advancement on the clearance (configuration_validity.hpp).
#include "pickplace/planning/configuration_validity.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace pickplace {

std::string obstacleLabel(const std::string& name) {
  if (name.empty()) return "nothing";
  if (name == "table") return "the table";
  return "'" + name + "'";
}

double pointSpeedBound(const ConfigurationValidity& validity, const JointVector& joint_speed) {
  return validity.motionBound().dot(joint_speed.cwiseAbs());
}

CurveCover::CurveCover(const ConfigurationValidity& validity, const JointVector& rate)
    : rate_(rate.cwiseAbs()), speed_(pointSpeedBound(validity, rate)) {
  // B = sum_i rate_i sum_{j>i} R_j rate_j, the inner sums from the last joint back.
  const JointVector& R = validity.motionBound();
  double beyond = 0;  // sum_{j>i} R_j rate_j
  for (int i = kDof - 1; i >= 0; --i) {
    growth_ += rate_[i] * beyond;
    beyond += R[i] * rate_[i];
  }
}

double CurveCover::span(double margin, double A) const {
  const double global = margin / speed_;
  // The root of A h + B h^2 / 2 = margin, in the form that does not cancel.
  const double local = 2 * margin / (A + std::sqrt(A * A + 2 * growth_ * margin));
  return std::max(global, std::isfinite(local) ? local : 0.0);
}

bool configurationFree(const ConfigurationValidity& validity, const JointVector& q,
                       const ContinuousCheck& check) {
  const double keep = check.clearance + check.resolution;
  return validity.clearance(q, keep) >= keep;
}

bool segmentFree(const ConfigurationValidity& validity, const JointVector& a, const JointVector& b,
                 const ContinuousCheck& check, int* checks) {
  int count = 0;
  const JointVector delta = b - a;
  // The segment as a curve over u in [0, 1], its joints moving by `delta` per unit of u. The
  // margin at u: how far any point may move from there and keep the clearance, measured as far
  // as `reach` asks; `span`: how far in u on either side the segment stays within it; `rate`:
  // how fast the points move there (m per unit of u).
  const CurveCover cover(validity, delta);
  const double speed = cover.speed();
  const double keep = check.clearance + check.resolution;
  JointVector lever;
  auto margin = [&](double u, double reach, double& span, double& rate) {
    ++count;
    const JointVector q = u >= 1 ? b : JointVector(a + u * delta);
    const double d = validity.look(q, reach + keep, lever) - check.clearance;
    rate = cover.rateAt(lever);
    span = cover.span(std::max(d, 0.0), rate);
    return d;
  };
  auto answer = [&](bool free) {
    if (checks != nullptr) *checks += count;
    return free;
  };
  double h0 = 0, h1 = 0, r0 = 0, r1 = 0;
  if (margin(0, speed, h0, r0) < check.resolution) return answer(false);
  if (margin(1, cover.reach(r0 + cover.growth(), 1), h1, r1) < check.resolution)
    return answer(false);
  // The stretches that neither end's look covers, halved where each is looked at, as
  // firstContact does, but breadth first: only whether a contact exists counts, not the first,
  // and most segments that fail (shortcuts through an obstacle, long steps of the search) fail
  // far from their ends, where the first levels look. A free segment costs the looks its cover
  // needs, in any order. Each look measures only as far as its stretch needs, from the rate
  // its nearer end bounds. The queue is a ring; when it is nearly full the newest stretch is
  // taken (depth first), which adds at most one stretch per level to it.
  struct Stretch {
    double ua, ub;  ///< the ends, in u
    double ha, hb;  ///< how far the looks there cover into it, in u
    double ra, rb;  ///< the points' rates there, m per unit of u
  };
  constexpr size_t kRing = 512, kDepthFirst = kRing - 64;
  std::array<Stretch, kRing> ring;
  size_t head = 0, tail = 0;  // taken from head (or tail - 1), put at tail
  if (!(speed > 0)) return answer(true);
  ring[tail++ % kRing] = {0, 1, h0, h1, r0, r1};
  while (tail > head) {
    const Stretch s = tail - head > kDepthFirst ? ring[--tail % kRing] : ring[head++ % kRing];
    const double open = (s.ub - s.ua) - s.ha - s.hb;  // not covered, in u
    if (open <= 0) continue;
    const double um = std::clamp(s.ua + s.ha + open / 2, s.ua, s.ub);
    const double rate =
        std::min(s.ra + cover.growth() * (um - s.ua), s.rb + cover.growth() * (s.ub - um));
    double hm = 0, rm = 0;
    if (margin(um, cover.reach(rate, std::max(um - s.ua, s.ub - um)), hm, rm) < check.resolution)
      return answer(false);
    if (tail - head + 2 > kRing)
      return answer(false);  // unreachable (the levels' bound): a contact
    ring[tail++ % kRing] = {s.ua, um, s.ha, hm, s.ra, rm};
    ring[tail++ % kRing] = {um, s.ub, hm, s.hb, rm, s.rb};
  }
  return answer(true);
}

}  // namespace pickplace
