// ROS trajectory_msgs/JointTrajectory as JSON (the message's fields, as rosbridge and
// rclpy's message conversion read them): every sample of the plan, in the controller's joint
// convention, time_from_start as builtin_interfaces/Duration {sec, nanosec}.
#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "formats/export_program.hpp"

namespace pickplace::exporting {
namespace {

void appendList(std::string& out, const JointVector& v) {
  out += '[';
  for (int i = 0; i < kDof; ++i) {
    if (i > 0) out += ", ";
    out += fmt::format("{}", v[i]);  // the shortest text that reads back as the same double
  }
  out += ']';
}

/// Whole seconds and nanoseconds (rounded to the nearest), nanosec in [0, 1e9).
std::pair<long long, long long> duration(double t) {
  const long long total = std::llround(t * 1e9);
  return {total / 1000000000LL, total % 1000000000LL};
}

}  // namespace

Result<ExportedProgram> writeJointTrajectory(const ControllerProgram& program,
                                             const ExportOptions& /*options*/) {
  const Plan& plan = *program.plan;
  const ControllerConvention& c = program.convention;
  std::string out =
      "{\n  \"header\": {\"stamp\": {\"sec\": 0, \"nanosec\": 0}, \"frame_id\": \"\"},\n";
  out += fmt::format("  \"joint_names\": {},\n",
                     nlohmann::json(program.joint_names)
                         .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  out += "  \"points\": [\n";
  const PlanSamples samples(plan);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const TrajectorySample& s = samples[k];
    const auto [sec, nanosec] = duration(s.t);
    out += "    {\"positions\": ";
    appendList(out, c.toController(s.q));
    out += ", \"velocities\": ";
    appendList(out, c.rateToController(s.qd));
    out += ", \"accelerations\": ";
    appendList(out, c.rateToController(s.qdd));
    out += fmt::format(", \"effort\": [], \"time_from_start\": {{\"sec\": {}, \"nanosec\": {}}}}}",
                       sec, nanosec);
    out += k + 1 < samples.size() ? ",\n" : "\n";
  }
  out += "  ]\n}\n";
  return exported(program, {{".json", std::move(out)}});
}

}  // namespace pickplace::exporting
