// pickplace robot export: a robot written out as URDF (with its limits side file) or as a DH
// robot file; and the text of `robot show` for a general chain (URDF), which has no DH table.
#include <fmt/format.h>

#include <filesystem>

#include "cli/cli_util.hpp"
#include "cli/commands.hpp"
#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/formats/atomic_file.hpp"
#include "pickplace/formats/urdf_file.hpp"

namespace pickplace::cli {

std::string chainText(const RobotModel& model) {
  std::string out =
      fmt::format("robot {} (general chain from {}: link {} to link {})\n\n", model.name(),
                  model.spec().source_file.empty() ? "a robot file" : model.spec().source_file,
                  model.spec().root_link, model.spec().tip_link);
  out +=
      "  i  name                  type       origin xyz[mm]                  origin rpy[deg]"
      "                 axis                 min        max        vmax       amax       jmax\n";
  for (int i = 0; i < kDof; ++i) {
    const JointSpec& j = model.joint(i);
    const bool prismatic = model.isPrismatic(i);
    const double unit = prismatic ? 1e3 : kRadToDeg;  // mm or deg
    const Vector3 p = j.chain.origin.translation() * 1e3;
    const Rpy rpy = rpyFromRotation(j.chain.origin.linear());
    out += fmt::format(
        "  {}  {:<20}  {:<9}  {:>9.3f} {:>9.3f} {:>9.3f}   {:>9.3f} {:>9.3f} {:>9.3f}   "
        "{:>6.3f} {:>6.3f} {:>6.3f}  {:>9.2f}  {:>9.2f}  {:>9.2f}  {:>9.2f}  {:>9.2f}\n",
        i + 1, j.name, prismatic ? "prismatic" : "revolute", p.x(), p.y(), p.z(),
        rpy.roll * kRadToDeg, rpy.pitch * kRadToDeg, rpy.yaw * kRadToDeg, j.chain.axis.x(),
        j.chain.axis.y(), j.chain.axis.z(), j.limits.min * unit, j.limits.max * unit,
        j.limits.max_velocity * unit, j.limits.max_acceleration * unit, j.limits.max_jerk * unit);
  }
  out += "  (limits in deg, deg/s, deg/s^2, deg/s^3; mm, mm/s, ... for prismatic joints)\n";
  const Pose& X_6F = model.flangeInLastJoint();
  const Rpy rpy = rpyFromRotation(X_6F.linear());
  out += fmt::format(
      "  flange in joint frame 6: xyz [{:.3f}, {:.3f}, {:.3f}] mm, rpy [{:.3f}, {:.3f}, "
      "{:.3f}] deg\n",
      X_6F.translation().x() * 1e3, X_6F.translation().y() * 1e3, X_6F.translation().z() * 1e3,
      rpy.roll * kRadToDeg, rpy.pitch * kRadToDeg, rpy.yaw * kRadToDeg);
  return out;
}

void addRobotExportCommand(CLI::App& robot) {
  auto* exporter = robot.add_subcommand(
      "export", "write the robot as URDF (with FILE.limits.yaml beside it) or as a DH robot file");
  struct Options {
    std::string robot, format, output;
  };
  auto options = std::make_shared<Options>();
  addRobotOption(*exporter, options->robot);
  exporter->add_option("--format", options->format, "urdf or dh-yaml")
      ->required()
      ->check(CLI::IsMember({"urdf", "dh-yaml"}));
  exporter->add_option("-o,--output", options->output, "output file ('-': stdout)")->required();
  exporter->callback([options] {
    const RobotModel model = loadRobotOrDie(options->robot);
    if (options->format == "dh-yaml") {
      writeOutput(options->output, orDie(robotToDhYaml(model)));
      return;
    }
    const std::string urdf = robotToUrdf(model);
    if (options->output == "-") {
      writeOutput("-", urdf);
      return;
    }
    // The URDF and its limits side file together, or neither.
    orDie(writeFilesAtomically(
        {{options->output, urdf}, {urdfLimitsPath(options->output), robotLimitsYaml(model)}}));
  });
}

}  // namespace pickplace::cli
