#include "pickplace/program/plan_json.hpp"

#include "pickplace/io/json.hpp"

#include <fmt/format.h>

#include <cmath>

namespace pickplace {
namespace {

using nlohmann::json;

json vec(const JointVector& v) {
  return json(std::vector<double>(v.data(), v.data() + kDof));
}
json vec(const Vector3& v) {
  return json({v.x(), v.y(), v.z()});
}
template <size_t N>
json vec(const std::array<double, N>& a) {
  return json(std::vector<double>(a.begin(), a.end()));
}
/// Infinity and NaN have no JSON form: null.
json number(double x) {
  return std::isfinite(x) ? json(x) : json(nullptr);
}

}  // namespace

json poseToJson(const Pose& X) {
  return {{"matrix", matrixJson(X)}, {"position", vectorJson(Vector3(X.translation()))}};
}

json planToJson(const Plan& plan, bool with_samples) {
  const PlanReport& report = plan.report;
  json out;
  out["units"] = {{"time", "s"}, {"angle", "rad"}, {"length", "m"}};
  out["source"] = plan.task.source;
  out["robot"] = plan.task.robot.name();
  out["cycle_time_s"] = report.cycle_time_s;
  out["dt"] = plan.dt;
  out["sample_count"] = plan.samples.size();
  json stages = json::array();
  for (const Stage& s : plan.stages) {
    stages.push_back({{"name", s.name},
                      {"kind", std::string(stageKindName(s.kind))},
                      {"start_s", s.start_s},
                      {"end_s", s.end_s},
                      {"duration_s", s.duration()},
                      {"task", s.task >= 0 ? json(s.task) : json(nullptr)},
                      {"context", s.context},
                      {"object", s.object.empty() ? json(nullptr) : json(s.object)},
                      {"first_sample", s.first_sample},
                      {"last_sample", s.last_sample}});
  }
  out["stages"] = stages;
  json tasks = json::array();
  for (const auto& t : plan.task.tasks) tasks.push_back({{"name", t.name}, {"object", t.object}});
  out["tasks"] = tasks;
  json events = json::array();
  for (const GripperEvent& e : plan.events) {
    events.push_back({{"event", e.kind == GripperEvent::Kind::Close ? "close" : "open"},
                      {"start_s", e.start_s},
                      {"end_s", e.end_s},
                      {"stage", e.stage},
                      {"object", e.object.empty() ? json(nullptr) : json(e.object)}});
  }
  out["gripper_events"] = events;
  out["peak_speed_fraction"] = vec(report.peak_speed_fraction);
  out["peak_acceleration_fraction"] = vec(report.peak_acceleration_fraction);
  out["min_manipulability"] = number(report.min_manipulability);
  out["min_manipulability_t"] = report.min_manipulability_t;
  out["min_manipulability_stage"] = report.min_manipulability_stage;
  out["min_table_clearance_m"] = number(report.min_table_clearance);
  out["tcp_path_length_m"] = report.tcp_path_length;
  out["ik_solves"] = report.ik_solves;
  out["warnings"] = report.warnings;
  out["table_z"] = plan.task.table_z ? json(*plan.task.table_z) : json(nullptr);
  json objects = json::array();
  for (const auto& o : plan.task.objects) {
    objects.push_back({{"name", o.name}, {"size", vec(o.size)}, {"pose", poseToJson(o.X_WG)}});
  }
  out["objects"] = objects;
  out["home"] = vec(plan.task.home);
  if (with_samples) {
    json t = json::array(), q = json::array(), qd = json::array(), qdd = json::array(),
         tcp = json::array(), stage = json::array();
    for (size_t k = 0; k < plan.samples.size(); ++k) {
      const TrajectorySample& s = plan.samples[k];
      t.push_back(s.t);
      q.push_back(vec(s.q));
      qd.push_back(vec(s.qd));
      qdd.push_back(vec(s.qdd));
      tcp.push_back(vec(Vector3(s.X_WT.translation())));
      stage.push_back(plan.stage_of_sample[k]);
    }
    out["samples"] = {{"t", t},        {"q", q},     {"qd", qd},
                      {"qdd", qdd},    {"tcp", tcp}, {"gripper", plan.gripper},
                      {"stage", stage}};
  }
  return out;
}

json runToJson(const Run& run, bool with_samples) {
  json out;
  out["ok"] = run.ok();
  json objects = json::array();
  for (const ObjectResult& o : run.objects) {
    objects.push_back({{"name", o.name},
                       {"size", vec(o.size)},
                       {"initial_pose", poseToJson(o.initial_pose)},
                       {"final_pose", poseToJson(o.final_pose)},
                       {"resting_on", o.resting_on.empty() ? json(nullptr) : json(o.resting_on)}});
  }
  out["objects"] = objects;
  auto event = [](const SimEvent& e) {
    return json{{"t", e.t},
                {"event", std::string(simEventName(e.kind))},
                {"object", e.object.empty() ? json(nullptr) : json(e.object)},
                {"message", e.message},
                {"stage", e.stage}};
  };
  json events = json::array(), violations = json::array();
  for (const SimEvent& e : run.events) events.push_back(event(e));
  for (const SimEvent& e : run.violations) violations.push_back(event(e));
  out["events"] = events;
  out["violations"] = violations;
  out["warnings"] = run.warnings;
  out["dt"] = run.dt;
  if (with_samples) {
    json t = json::array(), q = json::array(), tcp = json::array(), gripper = json::array(),
         held = json::array();
    for (const RunSample& s : run.samples) {
      t.push_back(s.t);
      q.push_back(vec(s.q));
      tcp.push_back(vec(Vector3(s.X_WT.translation())));
      gripper.push_back(s.gripper);
      held.push_back(s.held);
    }
    out["samples"] = {{"t", t}, {"q", q}, {"tcp", tcp}, {"gripper", gripper}, {"held", held}};
  }
  return out;
}

Result<std::string> planToCsv(const Plan& plan) {
  CsvOptions options;
  options.tcp = false;
  const char* names[] = {"tcp_x", "tcp_y", "tcp_z"};
  for (int c = 0; c < 3; ++c) {
    ExtraColumn column{names[c], {}};
    column.values.reserve(plan.samples.size());
    for (const auto& s : plan.samples)
      column.values.push_back(fmt::format("{}", s.X_WT.translation()[c]));
    options.extra.push_back(std::move(column));
  }
  ExtraColumn gripper{"gripper", {}};
  gripper.values.reserve(plan.gripper.size());
  for (double g : plan.gripper) gripper.values.push_back(fmt::format("{}", g));
  options.extra.push_back(std::move(gripper));
  return samplesToCsv(plan.samples, options);
}

}  // namespace pickplace
