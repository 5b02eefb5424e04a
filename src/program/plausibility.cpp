#include "program/plausibility.hpp"

#include <fmt/format.h>

#include <cmath>
#include <set>

namespace pickplace {

double armReach(const RobotModel& model) {
  double reach = 0;
  for (int i = 0; i < kDof; ++i) reach += std::hypot(model.dh(i).a, model.dh(i).d);
  return reach;
}

std::vector<std::string> plausibilityWarnings(const TaskFile& task,
                                              const std::vector<Step>& steps) {
  std::vector<std::string> warnings;
  const double reach = armReach(task.robot);
  if (!(reach > 0)) return warnings;
  const auto mm = [](double m) { return fmt::format("{:.6g} mm", m * 1e3); };
  std::set<double> speeds_said;
  for (const Step& step : steps) {
    if (step.kind != StageKind::Lin) continue;
    const double v = step.linear.speed;
    const bool slow = v < kSlowestSpeedPerReach * reach;
    const bool fast = v > kFastestSpeedPerReach * reach;
    if (!(slow || fast) || !speeds_said.insert(v).second) continue;
    warnings.push_back(fmt::format(
        "{}, stage '{}': a TCP speed of {}/s is implausibly {} for an arm of {} reach (below "
        "{} or above {} reaches per second): a unit slip (units.length)?",
        step.context, step.name, mm(v), slow ? "slow" : "fast", mm(reach), kSlowestSpeedPerReach,
        kFastestSpeedPerReach));
  }
  const double tool = task.robot.toolFrame().translation().norm();
  if (tool > kLargestPerReach * reach) {
    warnings.push_back(fmt::format(
        "the tool reaches {} from the flange, more than {} times the arm's reach of {}: a unit "
        "slip (units.length)?",
        mm(tool), kLargestPerReach, mm(reach)));
  }
  std::set<std::string> groups_said;  // a pattern's members share the size: said once
  for (const ObjectSpec& object : task.objects) {
    if (!object.group.empty() && groups_said.count(object.group)) continue;
    const double largest = object.size.maxCoeff(), smallest = object.size.minCoeff();
    if (largest > kLargestPerReach * reach || smallest < kSmallestPerReach * reach) {
      warnings.push_back(fmt::format(
          "object '{}' measures {} x {} x {}: implausibly {} for an arm of {} reach: a unit slip "
          "(units.length)?",
          object.name, mm(object.size.x()), mm(object.size.y()), mm(object.size.z()),
          largest > kLargestPerReach * reach ? "large" : "small", mm(reach)));
      if (!object.group.empty()) groups_said.insert(object.group);
    }
  }
  return warnings;
}

}  // namespace pickplace
