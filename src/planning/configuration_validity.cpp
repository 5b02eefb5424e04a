// The continuous checks: conservative advancement on the clearance (configuration_validity.hpp).
#include "pickplace/planning/configuration_validity.hpp"

#include <algorithm>
#include <array>

namespace pickplace {

std::string obstacleLabel(const std::string& name) {
  if (name.empty()) return "nothing";
  if (name == "table") return "the table";
  return "'" + name + "'";
}

double pointSpeedBound(const ConfigurationValidity& validity, const JointVector& joint_speed) {
  return validity.motionBound().dot(joint_speed.cwiseAbs());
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
  // The segment as a curve over u in [0, 1]: no point of the arm moves faster than `speed`, m per
  // unit of u. The margin at u: how far any point may move from there and keep the clearance,
  // measured as far as `reach` asks.
  const double speed = pointSpeedBound(validity, delta);
  const double keep = check.clearance + check.resolution;
  auto margin = [&](double u, double reach) {
    ++count;
    const JointVector q = u >= 1 ? b : JointVector(a + u * delta);
    return validity.clearance(q, reach + keep) - check.clearance;
  };
  auto answer = [&](bool free) {
    if (checks != nullptr) *checks += count;
    return free;
  };
  const double d0 = margin(0, speed);
  if (d0 < check.resolution) return answer(false);
  const double d1 = margin(1, speed);
  if (d1 < check.resolution) return answer(false);
  // The stretches that neither end's margin covers, halved where each is looked at, as
  // firstContact does, but breadth first: only whether a contact exists counts, not the first,
  // and most segments that fail (shortcuts through an obstacle, long steps of the search) fail
  // far from their ends, where the first levels look. A free segment costs the looks its cover
  // needs, in any order. The queue is a ring; when it is nearly full the newest stretch is taken
  // (depth first), which adds at most two stretches per level to it.
  struct Stretch {
    double ua, ub;  ///< the ends, in u
    double da, db;  ///< m: the margins there
  };
  constexpr size_t kRing = 512, kDepthFirst = kRing - 64;
  std::array<Stretch, kRing> ring;
  size_t head = 0, tail = 0;  // taken from head (or tail - 1), put at tail
  if (!(speed > 0)) return answer(true);
  ring[tail++ % kRing] = {0, 1, d0, d1};
  while (tail > head) {
    const Stretch s = tail - head > kDepthFirst ? ring[--tail % kRing] : ring[head++ % kRing];
    const double open = speed * (s.ub - s.ua) - s.da - s.db;  // m: not covered
    if (open <= 0) continue;
    const double um = std::clamp(s.ua + (s.da + open / 2) / speed, s.ua, s.ub);
    const double dm = margin(um, speed * std::max(um - s.ua, s.ub - um));
    if (dm < check.resolution) return answer(false);
    if (tail - head + 2 > kRing)
      return answer(false);  // unreachable (the levels' bound): a contact
    ring[tail++ % kRing] = {s.ua, um, s.da, dm};
    ring[tail++ % kRing] = {um, s.ub, dm, s.db};
  }
  return answer(true);
}

}  // namespace pickplace
