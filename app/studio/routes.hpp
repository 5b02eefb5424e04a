#pragma once
// The API's route bodies: plain functions from a parsed request to a JSON answer or an
// ApiError. Studio::handle (studio.cpp) does the dispatch, the robot selection and the
// exception barrier; these never see sockets.
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>

#include "pickplace/kinematics/ik.hpp"
#include "pickplace/program/planner.hpp"
#include "pickplace/robot/robot_model.hpp"
#include "studio/json_util.hpp"
#include "studio/studio.hpp"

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
  /// The robot files a task body may name, read once at start-up (the start-up task's `robot:`
  /// and --robot), by the name given there: a request never makes the server open a file.
  std::map<std::string, std::shared_ptr<const RobotModel>> robot_files;
  /// The mesh files of the start-up task's obstacles, read once at start-up (relative to its
  /// folder), by the name written in `mesh:`, in the file's own numbers: a task body may name
  /// these and no other (a request never makes the server open a file).
  std::map<std::string, std::shared_ptr<const TriangleMesh>> mesh_files;
};

// kinematics_routes.cpp
nlohmann::json robotJson(const RobotEntry& robot);
ApiResult<nlohmann::json> fkRoute(const RobotEntry& robot, const nlohmann::json& body);
ApiResult<nlohmann::json> ikRoute(const RobotEntry& robot, const nlohmann::json& body);

// jog_routes.cpp
/// The robot with the request's "tool" and "base" poses (the task's, as the page sends them)
/// instead of its own; the robot itself when the body has neither.
ApiResult<std::shared_ptr<const RobotEntry>> withRequestFrames(
    std::shared_ptr<const RobotEntry> robot, const nlohmann::json& body);
/// POST /api/jog: {"q", "axis": "+x".."-rz", "frame": "base"|"tool", "step" [m or rad]} -> one
/// Cartesian step of the TCP on the arm's IK branch, or why it stops (the arm stays).
ApiResult<nlohmann::json> jogRoute(const RobotEntry& robot, const nlohmann::json& body);

// program_routes.cpp. A task body is a task document (JSON object, the task file's structure),
// an edit envelope {"task": document, "original": {"yaml", "source"}} (the user's file as edited:
// read as that text edited in place, under its name: plan_json.hpp), or task YAML text; an
// empty body or {} is the default program. Robots: built-in names, or
// the robot the server was started with; a request never makes the server read other files.
/// GET /api/task: the start-up task (or the default program) as YAML text and as a document.
ApiResult<nlohmann::json> taskRoute(const TaskSource& startup, bool want_default);
/// POST /api/task/parse: YAML or JSON text -> the document (and whether it is a valid task).
ApiResult<nlohmann::json> taskParseRoute(const StudioConfig& config, const TaskSource& startup,
                                         const std::string& body);
/// POST /api/task/yaml: a document -> its YAML text (for "save").
ApiResult<nlohmann::json> taskYamlRoute(const std::string& body);
/// What ?max_samples= and ?decimals= ask of POST /api/plan.
struct PlanAnswerOptions {
  /// > 0: thin the samples to about this many (every k-th plus every stage boundary); 0: all.
  std::size_t max_samples = 0;
  /// >= 0: every sample value rounded to this many decimals of its SI unit; -1: full precision.
  int decimals = -1;
};
/// POST /api/plan: the plan as JSON text: cycle_time_s, samples, stages, the report, the
/// resolved scene, the robot model (program/plan_json.hpp's planToJsonText).
ApiResult<std::string> planRoute(const StudioConfig& config, const TaskSource& startup,
                                 const std::string& body, const PlanAnswerOptions& options = {});
/// POST /api/simulate: the simulated run of the same task.
ApiResult<nlohmann::json> simulateRoute(const StudioConfig& config, const TaskSource& startup,
                                        const std::string& body);
/// POST /api/plan/csv: the plan's samples as the CLI's `plan --csv` text.
ApiResult<std::string> planCsvRoute(const StudioConfig& config, const TaskSource& startup,
                                    const std::string& body);

/// The start-up task's robot when it is a file: the name as written and its path (relative
/// names resolved against the task's folder).
std::optional<std::pair<std::string, std::string>> taskRobotFile(const TaskSource& startup);
/// The task body planned, with the errors of POST /api/plan (422 with the stage that failed).
ApiResult<Plan> planRequest(const StudioConfig& config, const TaskSource& startup,
                            const std::string& body);

// export_routes.cpp
/// POST /api/export?format=urscript|rapid|krl|jointtrajectory[&name=N][&part=src|dat]: the
/// task body's program for the robot's controller as text (krl: the .src, or the .dat with
/// part=dat), a download named N (default "pickplace"); X-Pickplace-Convention says whether
/// the robot's controller convention is known (X-Pickplace-Note says what that means).
ApiResult<Response> exportRoute(const StudioConfig& config, const TaskSource& startup,
                                const std::string& body,
                                const std::map<std::string, std::string>& query);

/// Checks the start-up task and reads the meshes its obstacles name into startup.mesh_files;
/// the error names the file, line and field.
Result<void> checkTask(const StudioConfig& config, TaskSource& startup);

}  // namespace pickplace::studio
