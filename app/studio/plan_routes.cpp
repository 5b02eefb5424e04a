// POST /api/plan, /api/plan/csv, /api/simulate: a task body planned (and simulated) with the
// library; the answers are the CLI's JSON (program/plan_json.hpp) plus what the browser draws.
#include <algorithm>
#include <chrono>
#include <optional>
#include <vector>

#include "pickplace/formats/json.hpp"
#include "pickplace/formats/plan_json.hpp"
#include "pickplace/program/planner.hpp"
#include "pickplace/sim/simulator.hpp"
#include "studio/plan_json.hpp"

namespace pickplace::studio {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

/// A planning failure: 422 with the stage it belongs to (the error's location says which), the
/// expanded program's list of stages and the scene.
ApiError planError(const TaskFile& task, const Error& failure) {
  const ErrorLocation& where = failure.location;
  ApiError error = apiError(kUnprocessable, failure);
  error.details["stage"] = where.stage >= 0 ? nlohmann::json(where.stage) : nlohmann::json(nullptr);
  error.details["section"] = sectionOf(where);
  error.details["scene"] = sceneJson(task);
  if (where.stage >= 0) {
    error.details["stage_name"] = where.stage_name;
    if (where.task >= 0) error.details["task"] = where.task;
  }
  auto steps = expandProgram(task);
  if (!steps) return error;
  nlohmann::json stages = nlohmann::json::array();
  for (const Step& step : *steps) {
    stages.push_back(
        {{"name", step.name},
         {"kind", std::string(stageKindName(step.kind))},
         {"task", step.task >= 0 ? nlohmann::json(step.task) : nlohmann::json(nullptr)},
         {"context", step.context}});
  }
  error.details["stages"] = stages;
  return error;
}

struct Planned {
  ParsedTask parsed;
  Plan plan;
  double parse_ms = 0;
  double plan_ms = 0;
  /// keep_colliding: the plan collided (this error); `plan` is the plan as checked
  /// (PlanOptions::colliding_plan_out), its report's collisions and a clearance of 0.
  std::optional<Error> collision = std::nullopt;
};

struct PlanBodyOptions {
  /// A plan that fails on a collision alone is kept, for the page to play back and mark.
  bool keep_colliding = false;
  /// false: contacts are left to the simulator (as `pickplace simulate` does).
  bool check_collisions = true;
};

ApiResult<Planned> planBody(const StudioConfig& config, const TaskSource& startup,
                            const std::string& body, const PlanBodyOptions& how = {}) {
  const auto start = Clock::now();
  auto parsed = readTaskBody(config, startup, body);
  if (!parsed) return tl::unexpected(parsed.error());
  const double parse_ms = msSince(start);
  const auto plan_start = Clock::now();
  std::vector<PlanCollision> collisions;
  PlanOptions options;
  options.check_collisions = how.check_collisions;
  options.collisions_out = &collisions;
  std::optional<Plan> colliding;
  if (how.keep_colliding) options.colliding_plan_out = &colliding;
  auto plan = planProgram(*parsed->task, options);
  std::optional<Error> collision;
  if (!plan && colliding) {
    collision = plan.error();
    plan = std::move(*colliding);
  }
  if (!plan) return tl::unexpected(planError(*parsed->task, collision ? *collision : plan.error()));
  return Planned{std::move(*parsed), std::move(*plan), parse_ms, msSince(plan_start), collision};
}

}  // namespace

nlohmann::json sceneJson(const TaskFile& task) {
  nlohmann::json objects = nlohmann::json::array();
  for (const ObjectSpec& o : task.objects) {
    objects.push_back(
        {{"name", o.name}, {"size", vectorJson(o.size)}, {"matrix", matrixJson(o.X_WG)}});
  }
  return {{"objects", objects},
          {"obstacles", obstaclesJson(task.obstacles, ObstacleGeometry::ForDrawing)},
          {"table_z", task.table_z ? nlohmann::json(*task.table_z) : nlohmann::json(nullptr)}};
}

ApiResult<std::string> planRoute(const StudioConfig& config, const TaskSource& startup,
                                 const std::string& body, const PlanAnswerOptions& options) {
  auto planned = planBody(config, startup, body, {.keep_colliding = true});
  if (!planned) return tl::unexpected(planned.error());
  const Plan& plan = planned->plan;
  PlanJsonOptions json_options;
  json_options.max_samples = options.max_samples;
  json_options.sample_decimals = options.decimals;
  // The planner's refusal, as every error reads (kind, message, location).
  const nlohmann::json collision =
      planned->collision ? errorJson(*planned->collision) : nlohmann::json(nullptr);
  const nlohmann::json extra = {{"scene", sceneJson(plan.task)},
                                {"robot_model", robotJson(RobotEntry(plan.task.robot))},
                                {"collides", planned->collision.has_value()},
                                {"collision", collision},
                                {"parse_time_ms", planned->parse_ms},
                                {"planning_time_ms", planned->plan_ms}};
  return planToJsonText(plan, json_options, extra);
}

ApiResult<nlohmann::json> simulateRoute(const StudioConfig& config, const TaskSource& startup,
                                        const std::string& body) {
  // As `pickplace simulate`: contacts are the simulator's violations, not a failed plan.
  auto planned = planBody(config, startup, body, {.check_collisions = false});
  if (!planned) return tl::unexpected(planned.error());
  const auto start = Clock::now();
  const Run run = simulate(planned->plan);
  nlohmann::json j;
  j["cycle_time_s"] = planned->plan.report.cycle_time_s;
  j["ok"] = run.ok();
  j["run"] = runToJson(run, true);
  j["plan"] = planToJson(planned->plan, false);
  j["scene"] = sceneJson(planned->plan.task);
  j["planning_time_ms"] = planned->plan_ms;
  j["simulation_time_ms"] = msSince(start);
  return j;
}

ApiResult<Plan> planRequest(const StudioConfig& config, const TaskSource& startup,
                            const std::string& body) {
  auto planned = planBody(config, startup, body);
  if (!planned) return tl::unexpected(planned.error());
  return std::move(planned->plan);
}

ApiResult<std::string> planCsvRoute(const StudioConfig& config, const TaskSource& startup,
                                    const std::string& body) {
  auto planned = planBody(config, startup, body);
  if (!planned) return tl::unexpected(planned.error());
  auto csv = planToCsv(planned->plan);
  if (!csv) return apiFail(kInternalError, csv.error());
  return std::move(*csv);
}

}  // namespace pickplace::studio
