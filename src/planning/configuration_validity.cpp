// The continuous checks: conservative advancement on the clearance (configuration_validity.hpp).
#include "pickplace/planning/configuration_validity.hpp"

namespace pickplace {
namespace {

/// Bisection levels of the quick refusal: 15 points.
constexpr int kRefusalLevels = 4;

}  // namespace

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
  // A quick refusal first, at points in bisection order: a point closer than the clearance to
  // keep fails the stepping below as well (its steps never pass over such a point), and most
  // segments that fail (shortcuts through an obstacle) fail far from their ends.
  for (int level = 1; level <= kRefusalLevels; ++level) {
    const int n = 1 << level;
    for (int k = 1; k < n; k += 2) {
      ++count;
      const double u = static_cast<double>(k) / n;
      if (validity.clearance(a + u * delta, check.clearance) < check.clearance) {
        if (checks != nullptr) *checks += count;
        return false;
      }
    }
  }
  // The segment as a curve over u in [0, 1] at "speed" b - a per unit of u.
  const double t = firstContact(
      validity,
      [&](double u) {
        ++count;
        return JointVector(u >= 1 ? b : JointVector(a + u * delta));
      },
      1.0, delta, check);
  if (checks != nullptr) *checks += count;
  return t < 0;
}

}  // namespace pickplace
