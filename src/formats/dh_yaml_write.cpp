// A robot as a DH robot file (YAML, mm and deg): a DH model writes its own rows, a general chain
// (URDF) the rows dhModelOfChain finds for it (kinematics/dh_of_chain.hpp), or the reason.
#include <fmt/format.h>

#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/formats/urdf_file.hpp"
#include "pickplace/kinematics/dh_of_chain.hpp"

namespace pickplace {
namespace {

Result<std::string> writeDhYaml(const RobotModel& model) {
  const bool modified = model.convention() == DhConvention::Modified;
  std::string out = fmt::format(
      "# {} as DH rows (pickplace robot export; docs/robot-file.md), theta_i = q_i + offset:\n"
      "# {}\nname: \"{}\"\nunits: {{length: mm, angle: deg}}\nconvention: {}\njoints:\n",
      model.name(),
      modified ? "modified (Craig) DH, row i is RotX(alpha_{i-1}) TransX(a_{i-1}) RotZ(theta_i) "
                 "TransZ(d_i)"
               : "standard DH, row i is RotZ(theta_i) TransZ(d_i) TransX(a_i) RotX(alpha_i)",
      model.name(), modified ? "modified" : "standard");
  for (int i = 0; i < kDof; ++i) {
    const JointSpec& j = model.joint(i);
    out += fmt::format(
        "  - {{name: \"{}\", alpha: {:.15g}, a: {:.15g}, d: {:.15g}, offset: {:.15g}, min: "
        "{:.15g}, "
        "max: {:.15g}, max_velocity: {:.15g}, max_acceleration: {:.15g}, max_jerk: {:.15g}}}\n",
        j.name, j.dh.alpha * kRadToDeg, j.dh.a * 1e3, j.dh.d * 1e3, j.dh.theta_offset * kRadToDeg,
        j.limits.min * kRadToDeg, j.limits.max * kRadToDeg, j.limits.max_velocity * kRadToDeg,
        j.limits.max_acceleration * kRadToDeg, j.limits.max_jerk * kRadToDeg);
  }
  for (const auto& [key, X] :
       {std::pair{"base", model.baseFrame()}, std::pair{"tool", model.toolFrame()}}) {
    const Rpy rpy = rpyFromRotation(X.linear());
    const Vector3 p = X.translation() * 1e3;
    out += fmt::format(
        "{}: {{xyz: [{:.15g}, {:.15g}, {:.15g}], rpy: [{:.15g}, {:.15g}, {:.15g}]}}\n", key, p.x(),
        p.y(), p.z(), rpy.roll * kRadToDeg, rpy.pitch * kRadToDeg, rpy.yaw * kRadToDeg);
  }
  out += "poses:\n";
  for (const auto& [name, q] : model.namedPoses()) {
    const JointVector deg = q * kRadToDeg;
    out +=
        fmt::format("  \"{}\": [{:.15g}]\n", name, fmt::join(deg.data(), deg.data() + kDof, ", "));
  }
  return out;
}

}  // namespace

Result<std::string> robotToDhYaml(const RobotModel& model) {
  PICKPLACE_TRY(const RobotModel dh, dhModelOfChain(model));
  return writeDhYaml(dh);
}

}  // namespace pickplace
