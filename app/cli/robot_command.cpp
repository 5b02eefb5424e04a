// pickplace robot show: the DH table, limits and named poses of a robot.
#include <fmt/format.h>

#include <iostream>

#include "cli/cli_util.hpp"
#include "cli/commands.hpp"
#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/formats/robot_file.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"

namespace pickplace::cli {
namespace {

std::string robotText(const RobotModel& model) {
  if (!model.hasDh()) return chainText(model);
  const bool modified = model.convention() == DhConvention::Modified;
  std::string out =
      fmt::format("robot {} ({} DH)\n\n", model.name(), modified ? "modified (Craig)" : "standard");
  out += modified ? "  i  name          alpha_{i-1}[deg]  a_{i-1}[mm]   d_i[mm]  offset[deg]"
                  : "  i  name          alpha_i[deg]      a_i[mm]       d_i[mm]  offset[deg]";
  out += "   min[deg]   max[deg]  vmax[deg/s]  amax[deg/s^2]  jmax[deg/s^3]\n";
  for (int i = 0; i < kDof; ++i) {
    const JointSpec& j = model.joint(i);
    out += fmt::format(
        "  {}  {:<12} {:>12.4f} {:>14.3f} {:>9.3f} {:>12.4f} {:>10.2f} {:>10.2f} {:>12.2f} "
        "{:>14.2f} {:>14.2f}\n",
        i + 1, j.name, j.dh.alpha * kRadToDeg, j.dh.a * 1e3, j.dh.d * 1e3,
        j.dh.theta_offset * kRadToDeg, j.limits.min * kRadToDeg, j.limits.max * kRadToDeg,
        j.limits.max_velocity * kRadToDeg, j.limits.max_acceleration * kRadToDeg,
        j.limits.max_jerk * kRadToDeg);
  }
  out += "\nnamed poses [deg]:\n";
  for (const auto& [name, q] : model.namedPoses()) {
    const JointVector deg = q * kRadToDeg;
    out += fmt::format("  {:<8} {}\n", name, fmt::join(deg.data(), deg.data() + kDof, ", "));
  }
  out += "\nhome TCP pose in the world:\n" + formatPose(forwardKinematics(model, model.home()));
  return out;
}

}  // namespace

void addRobotCommand(CLI::App& app) {
  auto* robot = app.add_subcommand("robot", "inspect robot models");
  robot->require_subcommand(1);
  auto* show = robot->add_subcommand("show", "print the DH table, limits and named poses");
  struct Options {
    std::string robot;
    bool json = false;
    bool list = false;
  };
  auto options = std::make_shared<Options>();
  addRobotOption(*show, options->robot);
  show->add_flag("--json", options->json, "JSON in SI units (m, rad, rad/s, rad/s^2, rad/s^3)");
  show->callback([options] {
    const RobotModel model = loadRobotOrDie(options->robot);
    if (options->json) {
      std::cout << robotJson(model).dump(2) << "\n";
    } else {
      std::cout << robotText(model);
    }
  });
  addRobotExportCommand(*robot);
  auto* list = robot->add_subcommand("list", "list the built-in robots");
  list->callback([] {
    for (const auto& name : builtinRobotNames()) std::cout << name << "\n";
  });
}

}  // namespace pickplace::cli
