// The continuous checks: conservative advancement on the clearance (configuration_validity.hpp).
#include "pickplace/planning/configuration_validity.hpp"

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
  // The segment as a curve over u in [0, 1] at "speed" b - a per unit of u.
  int count = 0;
  const JointVector delta = b - a;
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
