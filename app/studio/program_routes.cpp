// POST /api/plan, /api/simulate, GET /api/task (temporary until the planner lands).
#include "studio/routes.hpp"

namespace pickplace::studio {

ApiResult<nlohmann::json> taskRoute(const RobotEntry&, const TaskSource& task) {
  return nlohmann::json{{"yaml", task.text}, {"source", task.name}};
}
ApiResult<nlohmann::json> planRoute(const RobotEntry&, const std::string&) {
  return apiFail(503, "the planner is not part of this build yet");
}
ApiResult<nlohmann::json> simulateRoute(const RobotEntry&, const std::string&) {
  return apiFail(503, "the simulator is not part of this build yet");
}
ApiResult<nlohmann::json> taskYamlRoute(const RobotEntry&, const std::string&) {
  return apiFail(503, "the planner is not part of this build yet");
}
ApiResult<std::string> planCsvRoute(const RobotEntry&, const std::string&) {
  return apiFail(503, "the planner is not part of this build yet");
}
Result<void> checkTask(const RobotEntry&, const TaskSource&) {
  return {};
}

}  // namespace pickplace::studio
