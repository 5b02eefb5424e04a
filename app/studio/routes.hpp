#pragma once
// The API's route bodies: plain functions from a parsed request to a JSON answer or an
// ApiError. Studio::handle (studio.cpp) does the dispatch, the robot selection and the
// exception barrier; these never see sockets.
#include <nlohmann/json.hpp>
#include <string>

#include "pickplace/kinematics/ik.hpp"
#include "pickplace/robot/robot_model.hpp"
#include "studio/json_util.hpp"

namespace pickplace::studio {

/// A robot with its IK solver, built once and shared by every request (read-only).
struct RobotEntry {
  explicit RobotEntry(RobotModel m) : model(std::move(m)), ik(model) {}
  RobotEntry(const RobotEntry&) = delete;
  RobotEntry& operator=(const RobotEntry&) = delete;
  RobotModel model;
  IkSolver ik;
};

/// The task the server started with: its text (YAML) and where it came from.
struct TaskSource {
  std::string text;  ///< empty: the default program
  std::string name;  ///< file name, or "default"
};

// kinematics_routes.cpp
nlohmann::json robotJson(const RobotEntry& robot);
ApiResult<nlohmann::json> fkRoute(const RobotEntry& robot, const nlohmann::json& body);
ApiResult<nlohmann::json> ikRoute(const RobotEntry& robot, const nlohmann::json& body);

// program_routes.cpp
/// GET /api/task: the start-up task as YAML text and as JSON.
ApiResult<nlohmann::json> taskRoute(const RobotEntry& robot, const TaskSource& task);
/// POST /api/plan: body is a task as JSON, or YAML text; empty or {} = the default program.
ApiResult<nlohmann::json> planRoute(const RobotEntry& robot, const std::string& body);
/// POST /api/simulate: the same body; the plan and the simulated run.
ApiResult<nlohmann::json> simulateRoute(const RobotEntry& robot, const std::string& body);
/// POST /api/task/yaml: a task as JSON -> its YAML text (for "save").
ApiResult<nlohmann::json> taskYamlRoute(const RobotEntry& robot, const std::string& body);
/// POST /api/plan/csv: the plan's samples as the CLI's `plan --csv` text.
ApiResult<std::string> planCsvRoute(const RobotEntry& robot, const std::string& body);

/// Checks a start-up task text; the error names the file, line and field.
Result<void> checkTask(const RobotEntry& robot, const TaskSource& task);

}  // namespace pickplace::studio
