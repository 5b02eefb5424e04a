#include "pickplace/formats/plan_json.hpp"

#include "pickplace/formats/json.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <tuple>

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

/// Writes numbers as JSON text: the shortest round-trip form (decimals < 0), or rounded to
/// `decimals` places with trailing zeros dropped ("0.5", "-0.123457", "2"); null when not finite.
class NumberWriter {
 public:
  NumberWriter(std::string& out, int decimals) : out_(out), decimals_(std::min(decimals, 17)) {}

  void operator()(double x) {
    if (!std::isfinite(x)) {
      out_ += "null";
      return;
    }
    if (decimals_ >= 0) {
      // Rounded in integers: x * 10^d to the nearest integer, printed with a decimal point.
      // |error| <= 0.5 * 10^-d (+ one rounding of the product, ~1e-16 |x|).
      const double scaled = x * kPow10[decimals_];
      if (std::abs(scaled) < 9e15) {
        fixed(std::llround(scaled));
        return;
      }
    }
    char buffer[32];
    out_.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, x).ptr);
  }

  template <class Vector>
  void array(const Vector& v, int n) {
    out_ += '[';
    for (int i = 0; i < n; ++i) {
      if (i > 0) out_ += ',';
      (*this)(v[i]);
    }
    out_ += ']';
  }

 private:
  static constexpr double kPow10[18] = {1e0, 1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,
                                        1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17};

  /// value * 10^-decimals_ as text.
  void fixed(long long value) {
    if (value == 0) {
      out_ += '0';  // and never "-0"
      return;
    }
    if (value < 0) out_ += '-';
    unsigned long long magnitude = value < 0 ? 0ull - static_cast<unsigned long long>(value)
                                             : static_cast<unsigned long long>(value);
    unsigned long long scale = 1;
    for (int i = 0; i < decimals_; ++i) scale *= 10;
    char buffer[24];
    out_.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, magnitude / scale).ptr);
    unsigned long long fraction = magnitude % scale;
    if (fraction == 0) return;
    int digits = decimals_;
    while (fraction % 10 == 0) {
      fraction /= 10;
      --digits;
    }
    buffer[0] = '.';
    for (int i = digits; i > 0; --i) {
      buffer[i] = static_cast<char>('0' + fraction % 10);
      fraction /= 10;
    }
    out_.append(buffer, static_cast<std::size_t>(digits) + 1);
  }

  std::string& out_;
  int decimals_;
};

/// `"name":[item(k) for every kept k]`, comma-separated.
template <class Item>
void writeColumn(std::string& out, const char* name, const std::vector<std::size_t>& kept,
                 Item item) {
  out += '"';
  out += name;
  out += "\":[";
  bool first = true;
  for (std::size_t k : kept) {
    if (!first) out += ',';
    first = false;
    item(k);
  }
  out += ']';
}

/// The samples object {"t", "q", "qd", "qdd", "tcp", "gripper", "stage"} of `samples`.
void writeSamples(std::string& out, const std::vector<TrajectorySample>& samples,
                  const std::vector<double>& gripper, const std::vector<int>& stage, int decimals) {
  NumberWriter number(out, decimals);
  std::vector<std::size_t> rows(samples.size());
  for (std::size_t r = 0; r < rows.size(); ++r) rows[r] = r;
  out += '{';
  writeColumn(out, "t", rows, [&](std::size_t r) { number(samples[r].t); });
  out += ',';
  writeColumn(out, "q", rows, [&](std::size_t r) { number.array(samples[r].q, kDof); });
  out += ',';
  writeColumn(out, "qd", rows, [&](std::size_t r) { number.array(samples[r].qd, kDof); });
  out += ',';
  writeColumn(out, "qdd", rows, [&](std::size_t r) { number.array(samples[r].qdd, kDof); });
  out += ',';
  writeColumn(out, "tcp", rows, [&](std::size_t r) {
    const Vector3 p = samples[r].X_WT.translation();
    number.array(p, 3);
  });
  out += ",\"gripper\":[";
  bool first = true;
  for (const double g : gripper) {
    if (!first) out += ',';
    first = false;
    number(g);
  }
  out += "],\"stage\":[";
  first = true;
  char buffer[16];
  for (const int s : stage) {
    if (!first) out += ',';
    first = false;
    out.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, s).ptr);
  }
  out += "]}";
}

/// An object's name by index, null for none.
json objectName(const Plan& plan, int i) {
  return i >= 0 ? json(plan.task.objects[static_cast<size_t>(i)].name) : json(nullptr);
}

}  // namespace

json gripperTimelineJson(const Plan& plan) {
  json actions = json::array();
  for (const GripperAction& a : plan.gripper_timeline.actions) {
    const GripperEvent& e = a.event;
    const bool closing = e.kind == GripperEvent::Kind::Close;
    actions.push_back({{"kind", closing ? "close" : "open"},
                       {"start_s", e.start_s},
                       {"end_s", e.end_s},
                       {"stage", e.stage},
                       {"object", e.object.empty() ? json(nullptr) : json(e.object)},
                       {"outcome", std::string(gripOutcomeName(a.outcome))},
                       {"attached", a.attaches() ? objectName(plan, a.object) : json(nullptr)},
                       {"released", a.releases() ? objectName(plan, a.object) : json(nullptr)},
                       {"concerns", objectName(plan, a.object)},
                       {"distance_m", number(a.distance)},
                       {"angle_rad", number(a.angle)},
                       {"reason", a.why.empty() ? json(nullptr) : json(a.why)},
                       {"pose", a.attaches() || a.releases() ? poseToJson(a.X_WG) : json(nullptr)},
                       {"held", objectName(plan, a.held)},
                       {"grasp", a.held >= 0 ? poseToJson(a.X_TO) : json(nullptr)},
                       {"tcp", poseToJson(a.X_WT)},
                       {"closed_start", a.closed_start},
                       {"closed_end", a.closed_end}});
  }
  return actions;
}

std::vector<std::size_t> thinnedSampleIndices(const Plan& plan, std::size_t max_samples) {
  const std::size_t n = plan.sample_times.size();
  std::vector<std::size_t> kept;
  if (max_samples == 0 || n <= max_samples) {
    kept.resize(n);
    for (std::size_t k = 0; k < n; ++k) kept[k] = k;
    return kept;
  }
  const std::size_t stride = (n + max_samples - 1) / max_samples;
  std::vector<char> keep(n, 0);
  for (std::size_t k = 0; k < n; k += stride) keep[k] = 1;
  keep[n - 1] = 1;
  for (const Stage& stage : plan.stages) {
    for (int index : {stage.first_sample, stage.last_sample}) {
      if (index >= 0 && static_cast<std::size_t>(index) < n)
        keep[static_cast<std::size_t>(index)] = 1;
    }
  }
  kept.reserve(max_samples + 2 * plan.stages.size() + 1);
  for (std::size_t k = 0; k < n; ++k) {
    if (keep[k]) kept.push_back(k);
  }
  return kept;
}

std::string planToJsonText(const Plan& plan, const PlanJsonOptions& options,
                           const nlohmann::json& extra) {
  json report = planToJson(plan, false);
  std::vector<std::size_t> kept;
  if (options.with_samples) {
    kept = thinnedSampleIndices(plan, options.max_samples);
    const std::size_t n = plan.sample_times.size();
    // The stages index the kept samples (every stage boundary is one of them).
    auto keptIndex = [&](const json& index) -> json {
      if (!index.is_number_integer() || index.get<long long>() < 0) return index;
      const auto at = std::lower_bound(kept.begin(), kept.end(), index.get<std::size_t>());
      return at == kept.end() ? json(nullptr) : json(at - kept.begin());
    };
    for (json& stage : report["stages"]) {
      stage["first_sample"] = keptIndex(stage["first_sample"]);
      stage["last_sample"] = keptIndex(stage["last_sample"]);
    }
    report["sample_count"] = kept.size();
    report["samples_total"] = n;
    report["sample_stride"] = options.max_samples == 0 || n <= options.max_samples
                                  ? std::size_t{1}
                                  : (n + options.max_samples - 1) / options.max_samples;
    report["sample_decimals"] =
        options.sample_decimals < 0 ? json(nullptr) : json(std::min(options.sample_decimals, 17));
  }
  if (extra.is_object()) {
    for (const auto& [key, value] : extra.items()) report[key] = value;
  }
  // Invalid UTF-8 in a name (say, from a request) must not make dump() throw.
  std::string out = report.dump(-1, ' ', false, json::error_handler_t::replace);
  if (!options.with_samples) return out;
  // ~24 numbers a sample: 8..10 characters each rounded to 6 places, up to 24 at full precision.
  const std::size_t per_number =
      options.sample_decimals < 0 ? 24 : static_cast<std::size_t>(options.sample_decimals) + 5;
  out.reserve(out.size() + kept.size() * (24 * per_number + 40) + 64);
  out.pop_back();  // the report's closing brace
  out += ",\"samples\":";
  // The kept samples evaluated once (the columns are written one after another).
  const PlanSamples samples(plan);
  std::vector<double> gripper;
  std::vector<int> stage;
  gripper.reserve(kept.size());
  stage.reserve(kept.size());
  for (const std::size_t k : kept) {
    gripper.push_back(samples.gripperAt(k));
    stage.push_back(plan.sample_times.stage(k));
  }
  writeSamples(out, samples.gather(kept), gripper, stage, options.sample_decimals);
  out += '}';
  return out;
}

std::string sampleColumnsJsonText(const std::vector<TrajectorySample>& rows,
                                  const std::vector<double>& gripper, const std::vector<int>& stage,
                                  int decimals) {
  std::string out;
  writeSamples(out, rows, gripper, stage, decimals);
  return out;
}

json poseToJson(const Pose& X) {
  return {{"matrix", matrixJson(X)}, {"position", vectorJson(Vector3(X.translation()))}};
}

json collisionsJson(const std::vector<PlanCollision>& collisions) {
  json out = json::array();
  for (const PlanCollision& c : collisions) {
    out.push_back({{"stage", c.stage},
                   {"part", c.part},
                   {"obstacle", c.obstacle},
                   {"t_s", c.t_s},
                   {"first_t_s", c.first_t_s},
                   {"last_t_s", c.last_t_s},
                   {"depth_m", c.depth_m}});
  }
  return out;
}

json obstacleJson(const Obstacle& o, ObstacleGeometry geometry) {
  json item = {{"name", o.name},
               {"shape", obstacleShapeName(o.shape)},
               {"pose", poseToJson(o.X_WO)},
               {"color", o.color.empty() ? json(nullptr) : json(o.color)}};
  const bool drawn = geometry == ObstacleGeometry::ForDrawing;
  if (drawn) item["matrix"] = matrixJson(o.X_WO);
  switch (o.shape) {
    case Obstacle::Shape::Box:
      item["size"] = vec(o.size);
      break;
    case Obstacle::Shape::Cylinder:
      item["radius"] = o.radius;
      item["height"] = o.height;
      break;
    case Obstacle::Shape::Sphere:
      item["radius"] = o.radius;
      break;
    case Obstacle::Shape::Mesh: {
      item["mesh"] = o.mesh_file;
      if (!drawn) {
        item["triangles"] = o.mesh.triangles.size();
        break;
      }
      // The triangles themselves (read at start-up): a viewer never asks for a file.
      json vertices = json::array();
      for (const Vector3& v : o.mesh.vertices) vertices.push_back({v.x(), v.y(), v.z()});
      json triangles = json::array();
      for (const auto& t : o.mesh.triangles) triangles.push_back({t[0], t[1], t[2]});
      item["vertices"] = std::move(vertices);
      item["triangles"] = std::move(triangles);
      break;
    }
  }
  return item;
}

json obstaclesJson(const std::vector<Obstacle>& obstacles, ObstacleGeometry geometry) {
  json out = json::array();
  for (const Obstacle& o : obstacles) out.push_back(obstacleJson(o, geometry));
  return out;
}

json planToJson(const Plan& plan, bool with_samples) {
  const PlanReport& report = plan.report;
  json out;
  out["units"] = {{"time", "s"}, {"angle", "rad"}, {"length", "m"}};
  out["source"] = plan.task.source;
  out["robot"] = plan.task.robot.name();
  out["cycle_time_s"] = report.cycle_time_s;
  out["dt"] = plan.dt;
  out["sample_count"] = plan.sample_times.size();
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
                      {"last_sample", s.last_sample},
                      {"zone_m", s.zone_m},
                      {"blend", s.blend ? json{{"start_s", s.blend->start_s},
                                               {"end_s", s.blend->end_s},
                                               {"reach_m", s.blend->reach_m}}
                                        : json(nullptr)}});
    if (s.kind == StageKind::Ptp || s.kind == StageKind::Lin) {
      json limits = json::array();
      for (const StageLimitSpan& span : s.limited_by) {
        limits.push_back({{"limit", span.limit}, {"from_s", span.from_s}, {"to_s", span.to_s}});
      }
      stages.back()["limited_by"] = std::move(limits);
    }
    if (!s.routed_around.empty()) {
      stages.back()["routed"] = {{"around", s.routed_around}, {"waypoints", s.routed_waypoints}};
    }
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
  out["gripper_timeline"] = gripperTimelineJson(plan);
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
  out["obstacles"] = obstaclesJson(plan.task.obstacles);
  out["collisions"] = collisionsJson(report.collisions);
  const PlanClearance& clearance = report.clearance;
  out["clearance_m"] = number(clearance.distance_m);
  out["clearance_at"] = std::isinf(clearance.distance_m) ? json(nullptr)
                                                         : json({{"part", clearance.part},
                                                                 {"obstacle", clearance.obstacle},
                                                                 {"t_s", clearance.t_s},
                                                                 {"stage", clearance.stage}});
  if (with_samples) {
    json t = json::array(), q = json::array(), qd = json::array(), qdd = json::array(),
         tcp = json::array(), gripper = json::array(), stage = json::array();
    const PlanSamples samples(plan);
    for (size_t k = 0; k < samples.size(); ++k) {
      const TrajectorySample& s = samples[k];
      t.push_back(s.t);
      q.push_back(vec(s.q));
      qd.push_back(vec(s.qd));
      qdd.push_back(vec(s.qdd));
      tcp.push_back(vec(Vector3(s.X_WT.translation())));
      gripper.push_back(samples.gripper(k));
      stage.push_back(samples.stage(k));
    }
    out["samples"] = {{"t", t},        {"q", q},     {"qd", qd},
                      {"qdd", qdd},    {"tcp", tcp}, {"gripper", gripper},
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
    json j{{"t", e.t},
           {"event", std::string(simEventName(e.kind))},
           {"object", e.object.empty() ? json(nullptr) : json(e.object)},
           {"message", e.message},
           {"stage", e.stage}};
    if (!e.part.empty()) {
      // A collision: which part, how deep, and the contact's span (from t to contact_to_s).
      j["part"] = e.part;
      j["depth_m"] = e.depth;
      j["contact_to_s"] = e.contact_to;
    }
    return j;
  };
  json events = json::array(), violations = json::array();
  for (const SimEvent& e : run.events) events.push_back(event(e));
  for (const SimEvent& e : run.violations) violations.push_back(event(e));
  out["events"] = events;
  out["violations"] = violations;
  out["warnings"] = run.warnings;
  out["dt"] = run.dt;
  // The closest any link came to the table or an object [m] (null with nothing to hit), and
  // where (collision/arm_collision.hpp).
  const ArmClearance& c = run.arm_clearance;
  const bool finite = std::isfinite(c.distance);
  out["arm_clearance_m"] = finite ? json(c.distance) : json(nullptr);
  out["arm_clearance_at"] =
      finite ? json{{"link", c.link}, {"obstacle", c.obstacle}, {"t", c.t}, {"stage", c.stage}}
             : json(nullptr);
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

namespace {
/// The plan's CSV layout: the samples with their TCP, then gripper and stage. `row(k)` gives
/// sample k, its gripper and its stage.
template <class Row>
std::string planLayoutCsv(size_t count, Row&& row) {
  CsvOptions options;
  options.tcp = true;
  options.extra = {{"gripper", {}}, {"stage", {}}};
  SampleCsvWriter writer(options);
  for (size_t k = 0; k < count; ++k) {
    const auto [sample, gripper, stage] = row(k);
    writer.beginRow(sample);
    writer.cell(gripper);
    writer.cell(stage);
    writer.endRow();
  }
  return writer.text();
}
}  // namespace

Result<std::string> trajectoryCsv(const std::vector<TrajectorySample>& samples,
                                  const std::vector<double>& gripper,
                                  const std::vector<int>& stage) {
  if (gripper.size() != samples.size() || stage.size() != samples.size())
    return fail(fmt::format("csv: {} gripper and {} stage values for {} samples", gripper.size(),
                            stage.size(), samples.size()));
  return planLayoutCsv(samples.size(), [&](size_t k) {
    return std::tuple<const TrajectorySample&, double, int>{samples[k], gripper[k], stage[k]};
  });
}

Result<std::string> planToCsv(const Plan& plan) {
  // Row by row in time order, each sample evaluated once (through the cache): no copy of the
  // samples is held beside the text.
  const PlanSamples samples(plan);
  return planLayoutCsv(samples.size(), [&](size_t k) {
    return std::tuple<const TrajectorySample&, double, int>{samples[k], samples.gripper(k),
                                                            samples.stage(k)};
  });
}

}  // namespace pickplace
