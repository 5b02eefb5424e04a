// pickplace robot show: the DH table, limits and named poses of a robot; robot list: the
// built-in robots with their reach and closed form.
#include <fmt/format.h>

#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "cli/cli_util.hpp"
#include "cli/commands.hpp"
#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/formats/json.hpp"
#include "pickplace/formats/robot_file.hpp"
#include "pickplace/kinematics/analytic_ik.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/kinematics/ik.hpp"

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

/// One built-in robot as `robot list` shows it: the solver class and the wrist centre's reach.
struct RobotSummary {
  std::string name;
  std::string solver;  ///< "opw", "ur" or "numeric"
  double reach = 0;    ///< m: the wrist centre's farthest distance from axis 1; 0 for numeric
};

RobotSummary summarise(const std::string& name) {
  const RobotModel model = loadRobotOrDie(name);
  RobotSummary s{name, IkSolver(model).solverClass(), 0};
  if (auto analytic = AnalyticIk::create(model)) s.reach = analytic->wristCentreReach();
  return s;
}

void printRobotList(bool json, bool names_only) {
  std::vector<RobotSummary> robots;
  for (const auto& name : builtinRobotNames()) robots.push_back(summarise(name));
  if (names_only) {
    for (const auto& r : robots) std::cout << r.name << "\n";
  } else if (json) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& r : robots) {
      nlohmann::json row;
      row["name"] = r.name;
      row["ik"] = r.solver;
      row["wrist_centre_reach_m"] =
          r.solver == "numeric" ? nlohmann::json() : nlohmann::json(r.reach);
      j.push_back(std::move(row));
    }
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "robot               ik        reach[mm]  (the wrist centre's farthest distance "
                 "from axis 1, limits ignored)\n";
    for (const auto& r : robots) {
      const std::string reach = r.solver == "numeric" ? "-" : fmt::format("{:.1f}", r.reach * 1e3);
      std::cout << fmt::format("{:<19} {:<8} {:>10}\n", r.name, r.solver, reach);
    }
  }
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
      std::cout << dumpJson(robotJson(model), 2) << "\n";
    } else {
      std::cout << robotText(model);
    }
  });
  addRobotExportCommand(*robot);
  auto* list = robot->add_subcommand(
      "list", "list the built-in robots: closed form (opw, ur) or numeric IK, reach [mm]");
  list->add_flag("--json", options->json,
                 "JSON: [{name, ik, wrist_centre_reach_m}] (reach in m, null for numeric)");
  list->add_flag("--names", options->list, "the names only, one a line");
  list->callback([options] { printRobotList(options->json, options->list); });
}

}  // namespace pickplace::cli
