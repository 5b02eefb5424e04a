// Every route of the studio's API and its errors, through Studio::handle (no sockets), and the
// real server on an ephemeral port for what httplib itself does (body limit, JSON errors).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "default_studio.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/formats/plan_json.hpp"
#include "pickplace/formats/robot_file.hpp"
#include "pickplace/formats/task_file.hpp"
#include "pickplace/formats/yaml_json.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/program/planner.hpp"
#include "studio/plan_json.hpp"
#include "studio/server.hpp"
#include "studio/studio.hpp"
// Last: httplib.h brings <resolv.h>, whose `_res` macro breaks Eigen's headers.
#include <httplib.h>

namespace pickplace::studio {
namespace {

using nlohmann::json;

const Studio& studio() {
  return test::defaultStudio();
}

Response call(const std::string& method, const std::string& path, const std::string& body = "",
              std::map<std::string, std::string> query = {}) {
  Request request;
  request.method = method;
  request.path = path;
  request.body = body;
  request.query = std::move(query);
  return studio().handle(request);
}

json parsed(const Response& response) {
  EXPECT_EQ(response.content_type, "application/json") << response.body.substr(0, 200);
  return json::parse(response.body);
}

/// Every error answer: the sentence, the status, the kind (a 4xx always has one) and the
/// location (an object: the fields of the place that are known).
void expectErrorFields(const json& j, int status) {
  ASSERT_TRUE(j.contains("error") && j["error"].is_string()) << j;
  EXPECT_EQ(j["status"], status) << j;
  ASSERT_TRUE(j.contains("kind")) << j;
  if (status < 500) {
    ASSERT_TRUE(j["kind"].is_string()) << j;
    const std::string kind = j["kind"];
    EXPECT_TRUE(kind == "bad_input" || kind == "unreachable" || kind == "limit" ||
                kind == "collision" || kind == "singularity" || kind == "io")
        << kind;
  }
  ASSERT_TRUE(j.contains("location")) << j;
  EXPECT_TRUE(j["location"].is_object()) << j;
}

void expectError(const Response& response, int status, const std::string& fragment) {
  EXPECT_EQ(response.status, status) << response.body;
  const json j = parsed(response);
  expectErrorFields(j, status);
  ASSERT_TRUE(j.contains("error")) << response.body;
  EXPECT_NE(j["error"].get<std::string>().find(fragment), std::string::npos)
      << "message: " << j["error"];
}

std::string qJson(const JointVector& q) {
  return json{{"q", std::vector<double>(q.data(), q.data() + kDof)}}.dump();
}

// ------------------------------------------------------------------ health, robot, robots

TEST(StudioApi, HealthAndRobots) {
  const Response health = call("GET", "/api/health");
  EXPECT_EQ(health.status, 200);
  EXPECT_EQ(parsed(health)["ok"], true);
  const json robots = parsed(call("GET", "/api/robots"));
  EXPECT_EQ(robots["default"], "seed6r");
  EXPECT_NE(std::find(robots["robots"].begin(), robots["robots"].end(), "ur5"),
            robots["robots"].end());
}

TEST(StudioApi, RobotHasJointsLimitsAndHome) {
  const Response response = call("GET", "/api/robot");
  ASSERT_EQ(response.status, 200);
  const json j = parsed(response);
  EXPECT_EQ(j["name"], "seed6r");
  EXPECT_EQ(j["convention"], "modified");
  ASSERT_EQ(j["joints"].size(), 6u);
  EXPECT_NEAR(j["joints"][0]["d"].get<double>(), 0.060, 1e-12);
  EXPECT_NEAR(j["joints"][2]["a"].get<double>(), 0.150, 1e-12);
  EXPECT_NEAR(j["joints"][5]["max"].get<double>(), 2 * kPi, 1e-9);
  EXPECT_EQ(j["home"].size(), 6u);
  // Home TCP of the reference: (20, 0, 340) mm.
  EXPECT_NEAR(j["home_tcp"]["position"][0].get<double>(), 0.020, 1e-9);
  EXPECT_NEAR(j["home_tcp"]["position"][2].get<double>(), 0.340, 1e-9);
  EXPECT_EQ(j["ik"]["analytic"], true);
}

TEST(StudioApi, RobotByNameAndUnknownRobot) {
  const json ur5 = parsed(call("GET", "/api/robot", "", {{"robot", "ur5"}}));
  EXPECT_EQ(ur5["name"], "ur5");
  expectError(call("GET", "/api/robot", "", {{"robot", "nosuch"}}), 400, "unknown robot 'nosuch'");
  // A request cannot make the server read files.
  expectError(call("GET", "/api/robot", "", {{"robot", "/etc/passwd"}}), 400, "unknown robot");
}

// ------------------------------------------------------------------ fk

TEST(StudioApi, FkMatchesTheLibraryAndTheReference) {
  const RobotModel model = *loadRobot("seed6r");
  JointVector q;
  q << 1, -0.5, 0.5, 0.66, -0.9, 1.5;
  const Response response = call("POST", "/api/fk", qJson(q));
  ASSERT_EQ(response.status, 200) << response.body;
  const json j = parsed(response);
  // The reference's second FK check, in mm.
  EXPECT_NEAR(j["position"][0].get<double>() * 1e3, -81.660244, 1e-6);
  EXPECT_NEAR(j["position"][1].get<double>() * 1e3, -63.693911, 1e-6);
  EXPECT_NEAR(j["position"][2].get<double>() * 1e3, 392.136806, 1e-6);
  const Pose X = forwardKinematics(model, q);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      EXPECT_NEAR(
          j["matrix"][static_cast<std::size_t>(r)][static_cast<std::size_t>(c)].get<double>(),
          X.matrix()(r, c), 1e-12);
    }
  }
  EXPECT_EQ(j["frames"].size(), 8u);
  EXPECT_EQ(j["axes"].size(), 6u);
  EXPECT_EQ(j["within_limits"], true);
  EXPECT_GT(j["manipulability"].get<double>(), 0.0);
}

TEST(StudioApi, FkInDegreesAndOutsideLimits) {
  const json deg = parsed(call("POST", "/api/fk", R"({"q_deg": [0, 0, 0, 0, 0, 0]})"));
  EXPECT_NEAR(deg["position"][0].get<double>(), 0.020, 1e-12);
  const json outside = parsed(call("POST", "/api/fk", R"({"q_deg": [190, 0, 0, 0, 0, 0]})"));
  EXPECT_EQ(outside["within_limits"], false);
  EXPECT_EQ(outside["joints_outside_limits"], json::array({1}));
}

TEST(StudioApi, FkErrors) {
  expectError(call("POST", "/api/fk", "{}"), 400, "\"q\" is missing");
  expectError(call("POST", "/api/fk", R"({"q": [1, 2, 3]})"), 400, "expected 6 numbers, got 3");
  expectError(call("POST", "/api/fk", R"({"q": [1, 2, 3, 4, 5, "x"]})"), 400,
              "q[5]: expected a number");
  expectError(call("POST", "/api/fk", "{\"q\": [1, 2"), 400, "not valid JSON");
  expectError(call("POST", "/api/fk", "[1, 2, 3]"), 400, "must be a JSON object");
  expectError(call("POST", "/api/fk", R"({"q": [0,0,0,0,0,0], "robot": 5})"), 400, "robot");
  expectError(call("POST", "/api/fk", R"({"q": [0,0,0,0,0,0], "robot": "nosuch"})"), 400,
              "unknown robot");
}

// ------------------------------------------------------------------ ik

TEST(StudioApi, IkReturnsEveryBranchAndTheReferenceSolution) {
  const RobotModel model = *loadRobot("seed6r");
  JointVector q;
  q << -2.3939, -0.0103, -1.0029, 0.5358, -1.7353, 2.8887;  // the reference's IK test 1
  const Pose X = forwardKinematics(model, q);
  json body;
  json rows = json::array();
  for (int r = 0; r < 4; ++r) {
    rows.push_back({X.matrix()(r, 0), X.matrix()(r, 1), X.matrix()(r, 2), X.matrix()(r, 3)});
  }
  body["pose"] = {{"matrix", rows}};
  body["reference"] = std::vector<double>(q.data(), q.data() + kDof);
  const Response response = call("POST", "/api/ik", body.dump());
  ASSERT_EQ(response.status, 200) << response.body;
  const json j = parsed(response);
  EXPECT_EQ(j["reachable"], true);
  EXPECT_EQ(j["failure"], "none");
  EXPECT_GE(j["solutions"].size(), 8u);
  bool found = false;
  for (const auto& s : j["solutions"]) {
    JointVector qs;
    for (int i = 0; i < kDof; ++i) qs[i] = s["q"][static_cast<std::size_t>(i)].get<double>();
    EXPECT_TRUE(forwardKinematics(model, qs).isApprox(X, 1e-9));
    EXPECT_FALSE(s["branch"].get<std::string>().empty());
    if ((qs - q).cwiseAbs().maxCoeff() < 1e-9) found = true;
  }
  EXPECT_TRUE(found);
  // The nearest solution to the reference is the reference itself.
  ASSERT_TRUE(j["nearest"].is_number_integer());
  for (int i = 0; i < kDof; ++i) {
    EXPECT_NEAR(j["q"][static_cast<std::size_t>(i)].get<double>(), q[i], 1e-9);
  }
}

TEST(StudioApi, IkPositionRpyAndUnreachable) {
  // The report's pick pose, tool down: reachable.
  const json pick =
      parsed(call("POST", "/api/ik",
                  R"({"pose": {"position": [0.17, 0, 0], "rpy": [3.141592653589793, 0, 0]}})"));
  EXPECT_EQ(pick["reachable"], true);
  EXPECT_TRUE(pick["branch"].is_string());
  // 2 m away: out of reach, a 200 answer that says why.
  const Response far = call("POST", "/api/ik", R"({"pose": {"position": [2, 0, 0]}})");
  ASSERT_EQ(far.status, 200);
  const json j = parsed(far);
  EXPECT_EQ(j["reachable"], false);
  EXPECT_EQ(j["failure"], "out_of_reach");
  EXPECT_TRUE(j["message"].is_string());
  EXPECT_TRUE(j["solutions"].empty());
  EXPECT_TRUE(j["nearest"].is_null());
}

TEST(StudioApi, IkErrors) {
  expectError(call("POST", "/api/ik", "{}"), 400, "\"pose\" is missing");
  expectError(call("POST", "/api/ik", R"({"pose": {"position": [0, 0]}})"), 400,
              "pose.position: expected 3 numbers");
  expectError(
      call("POST", "/api/ik", R"({"pose": {"matrix": [[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}})"),
      400, "not orthonormal");
  expectError(
      call("POST", "/api/ik", R"({"pose": {"matrix": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[1,0,0,1]]}})"),
      400, "last row");
  expectError(call("POST", "/api/ik", R"({"pose": {"position": [0.2, 0, 0.1]}, "reference": [1]})"),
              400, "reference: expected 6 numbers");
  expectError(
      call("POST", "/api/ik", R"({"pose": {"position": [0,0,0], "quaternion": [0,0,0,0]}})"), 400,
      "zero quaternion");
}

// ------------------------------------------------------------------ routing errors

TEST(StudioApi, RoutingErrors) {
  expectError(call("GET", "/api/nope"), 404, "no API route /api/nope");
  const Response get_fk = call("GET", "/api/fk");
  expectError(get_fk, 405, "use POST");
  EXPECT_EQ(get_fk.headers.at("Allow"), "POST");
  expectError(call("POST", "/api/robot"), 405, "use GET");
  expectError(call("DELETE", "/api/plan"), 405, "use POST");
  expectError(call("POST", "/index.html"), 405, "only GET serves files");
}

TEST(StudioApi, BodyOverTheLimitIsRefused) {
  StudioConfig config;
  config.max_body_bytes = 1000;
  const Studio small = *Studio::create(config);
  Request request;
  request.method = "POST";
  request.path = "/api/fk";
  request.body = std::string(1001, ' ');
  expectError(small.handle(request), 413, "over the limit of 1000 bytes");
}

TEST(StudioApi, HandlersNeverThrowOnGarbage) {
  std::mt19937_64 rng(42);
  const std::vector<std::string> paths = {"/api/fk",         "/api/ik",       "/api/plan",
                                          "/api/simulate",   "/api/plan/csv", "/api/task/yaml",
                                          "/api/task/parse", "/api/robot"};
  const std::vector<std::string> seeds = {
      "{\"q\": null}",
      "{\"pose\": []}",
      "{\"pose\": {\"matrix\": [[1]]}}",
      "null",
      "[]",
      "\"x\"",
      "{\"objects\": 5}",
      "{\"tasks\": [{\"pick\": 1}]}",
      "robot: [",
      "- a\n- b",
      "{\"robot\": {}}",
      "{\"motion\": {\"dt\": -1}}",
      "{\"objects\": [{\"name\": \"c\", \"size\": [0, 0, 0]}]}"};
  for (int n = 0; n < 200; ++n) {
    std::string body = seeds[static_cast<std::size_t>(n) % seeds.size()];
    if (n >= static_cast<int>(seeds.size())) {
      std::uniform_int_distribution<int> byte(0, 255);
      for (int k = 0; k < 8; ++k) {
        std::uniform_int_distribution<std::size_t> at(0, body.size());
        body.insert(at(rng), 1, static_cast<char>(byte(rng)));
      }
    }
    for (const auto& path : paths) {
      const Response response = call(path == "/api/robot" ? "GET" : "POST", path, body);
      EXPECT_TRUE(response.status == 200 || response.status == 400 || response.status == 422)
          << path << " " << response.status << " " << response.body.substr(0, 300);
      if (response.content_type == "application/json") {
        ASSERT_TRUE(json::accept(response.body)) << path;
        if (response.status != 200) expectErrorFields(json::parse(response.body), response.status);
      }
    }
  }
}

// ------------------------------------------------------------------ task, plan, simulate

std::string defaultDocument() {
  const json task = parsed(call("GET", "/api/task"));
  return task["document"].dump();
}

double cycleTime(const std::string& body) {
  const Response response = call("POST", "/api/plan", body);
  EXPECT_EQ(response.status, 200) << response.body.substr(0, 500);
  return parsed(response)["cycle_time_s"].get<double>();
}

TEST(StudioApi, TaskIsTheDefaultProgram) {
  const json task = parsed(call("GET", "/api/task"));
  EXPECT_EQ(task["source"], "default program");
  EXPECT_EQ(task["yaml"], std::string(defaultTaskYaml()));
  EXPECT_EQ(task["document"]["objects"][0]["name"], "cube");
  EXPECT_EQ(task["document"]["tasks"][0]["place"]["xyz"], json::array({0, 170, 0}));
  const json again = parsed(call("GET", "/api/task", "", {{"default", "1"}}));
  EXPECT_EQ(again["document"], task["document"]);
}

TEST(StudioApi, PlanOfTheDefaultProgram) {
  const Response response = call("POST", "/api/plan", "");
  ASSERT_EQ(response.status, 200) << response.body.substr(0, 500);
  const json j = parsed(response);
  const Plan plan = *planTaskText("", "<default program>");
  EXPECT_DOUBLE_EQ(j["cycle_time_s"].get<double>(), plan.report.cycle_time_s);
  EXPECT_GT(j["cycle_time_s"].get<double>(), 0.0);
  ASSERT_TRUE(j.contains("samples"));
  EXPECT_EQ(j["samples"]["t"].size(), plan.sample_times.size());
  EXPECT_EQ(j["samples"]["q"].size(), plan.sample_times.size());
  EXPECT_EQ(j["samples"]["qd"].size(), plan.sample_times.size());
  EXPECT_EQ(j["samples"]["qdd"].size(), plan.sample_times.size());
  EXPECT_EQ(j["stages"].size(), plan.stages.size());
  EXPECT_GE(j["stages"].size(), 8u);
  EXPECT_EQ(j["scene"]["objects"][0]["name"], "cube");
  EXPECT_EQ(j["robot_model"]["name"], "seed6r");
  EXPECT_TRUE(j.contains("peak_speed_fraction"));
  // {} is the default program too, and so are its YAML text and its document.
  EXPECT_DOUBLE_EQ(cycleTime("{}"), plan.report.cycle_time_s);
  EXPECT_DOUBLE_EQ(cycleTime(std::string(defaultTaskYaml())), plan.report.cycle_time_s);
  EXPECT_DOUBLE_EQ(cycleTime(defaultDocument()), plan.report.cycle_time_s);
}

TEST(StudioApi, PlanAsThePageAsksForIt) {
  // What web/src/program.js asks on every edit: about 1000 samples, rounded to 1e-6.
  const Response response =
      call("POST", "/api/plan", "{}", {{"max_samples", "1000"}, {"decimals", "6"}});
  ASSERT_EQ(response.status, 200) << response.body.substr(0, 500);
  const json j = parsed(response);
  const Plan plan = *planTaskText("", "<default program>");
  const std::vector<std::size_t> kept = thinnedSampleIndices(plan, 1000);
  EXPECT_DOUBLE_EQ(j["cycle_time_s"].get<double>(), plan.report.cycle_time_s);
  EXPECT_EQ(j["sample_decimals"], 6);
  EXPECT_EQ(j["samples_total"], plan.sample_times.size());
  EXPECT_EQ(j["sample_count"], kept.size());
  ASSERT_EQ(j["samples"]["q"].size(), kept.size());
  for (std::size_t row = 0; row < kept.size(); ++row) {
    const TrajectorySample s = PlanSamples(plan).evaluate(kept[row]);
    ASSERT_NEAR(j["samples"]["t"][row].get<double>(), s.t, 0.5e-6 + 1e-13);
    for (std::size_t i = 0; i < std::size_t{kDof}; ++i) {
      ASSERT_NEAR(j["samples"]["q"][row][i].get<double>(), s.q[static_cast<Eigen::Index>(i)],
                  0.5e-6 + 1e-13)
          << row;
    }
  }
  EXPECT_EQ(j["stages"].size(), plan.stages.size());
  EXPECT_EQ(j["scene"]["objects"][0]["name"], "cube");
  EXPECT_EQ(j["robot_model"]["name"], "seed6r");
  EXPECT_TRUE(j["planning_time_ms"].is_number());
  // A fifth of the full answer's size, or less.
  EXPECT_LT(response.body.size() * 5, call("POST", "/api/plan", "{}").body.size());
  // Query errors.
  expectError(call("POST", "/api/plan", "{}", {{"max_samples", "-3"}}), 400, "max_samples");
  expectError(call("POST", "/api/plan", "{}", {{"max_samples", "ten"}}), 400, "not a count");
  expectError(call("POST", "/api/plan", "{}", {{"decimals", "18"}}), 400, "from 0 to 17");
  expectError(call("POST", "/api/plan", "{}", {{"decimals", ""}}), 400, "decimals");
  // A failing plan is still a 422 with its stage, whatever the query.
  json far = json::parse(defaultDocument());
  far["tasks"][0]["place"]["xyz"] = {900, 0, 0};
  const Response unreachable =
      call("POST", "/api/plan", far.dump(), {{"max_samples", "1000"}, {"decimals", "6"}});
  EXPECT_EQ(unreachable.status, 422);
  EXPECT_TRUE(parsed(unreachable)["stage"].is_number_integer());
}

TEST(StudioApi, EditingThePlacePoseChangesTheCycleTime) {
  json document = json::parse(defaultDocument());
  const double before = cycleTime(document.dump());
  document["tasks"][0]["place"]["xyz"] = {-120, 120, 0};
  const double after = cycleTime(document.dump());
  EXPECT_NE(before, after);
}

TEST(StudioApi, PlanErrorsNameTheirStage) {
  json document = json::parse(defaultDocument());
  // An unknown object: the task file is invalid at tasks[0].
  json bad = document;
  bad["tasks"][0]["pick"] = "cub";
  const Response invalid = call("POST", "/api/plan", bad.dump());
  expectError(invalid, 422, "tasks[0]");
  EXPECT_EQ(parsed(invalid)["section"], "tasks.0");
  EXPECT_EQ(parsed(invalid)["stage"], "task");
  // The reader's place as fields: the request, the line and column of the YAML the body was
  // planned from, the key.
  const json where = parsed(invalid)["location"];
  EXPECT_EQ(parsed(invalid)["kind"], "bad_input");
  EXPECT_EQ(where["file"], "<request>");
  EXPECT_EQ(where["field"], "tasks[0].pick");
  EXPECT_GT(where["line"].get<int>(), 1);
  EXPECT_GT(where["column"].get<int>(), 1);
  EXPECT_NE(parsed(invalid)["error"].get<std::string>().find(
                fmt::format("<request>:{}:{}: tasks[0].pick: no object 'cub'",
                            where["line"].get<int>(), where["column"].get<int>())),
            std::string::npos)
      << parsed(invalid)["error"];
  // A place pose out of reach: planning fails at a stage of task 1.
  json far = document;
  far["tasks"][0]["place"]["xyz"] = {900, 0, 0};
  const Response unreachable = call("POST", "/api/plan", far.dump());
  EXPECT_EQ(unreachable.status, 422) << unreachable.body;
  const json j = parsed(unreachable);
  EXPECT_NE(j["error"].get<std::string>().find("task 1"), std::string::npos) << j["error"];
  EXPECT_TRUE(j["stage"].is_number_integer()) << unreachable.body;
  EXPECT_EQ(j["task"], 0);
  EXPECT_EQ(j["section"], "tasks.0");
  EXPECT_GE(j["stages"].size(), 8u);
  EXPECT_EQ(j["scene"]["objects"].size(), 1u);
  // The planner's place as fields, and the details agree with them.
  EXPECT_EQ(j["kind"], "unreachable");
  EXPECT_EQ(j["location"]["task"], 0);
  EXPECT_EQ(j["location"]["stage"], j["stage"]);
  EXPECT_EQ(j["location"]["stage_name"], j["stage_name"]);
  EXPECT_EQ(j["stages"][j["stage"].get<std::size_t>()]["name"], j["stage_name"]);
  EXPECT_FALSE(j["location"].contains("line"));
  EXPECT_NE(j["error"].get<std::string>().find(fmt::format("task 1 (pick cube), stage '{}': ",
                                                           j["stage_name"].get<std::string>())),
            std::string::npos)
      << j["error"];
  // Malformed bodies.
  expectError(call("POST", "/api/plan", "{\"tasks\": ["), 400, "not valid JSON");
  expectError(call("POST", "/api/plan", "tasks: [\n  - pick: [\n"), 400, "<request>");
  expectError(call("POST", "/api/plan", "- 1\n- 2\n"), 400, "must be a mapping");
  // Robot files: only built-in names.
  json file_robot = document;
  file_robot["robot"] = "/etc/passwd.yaml";
  expectError(call("POST", "/api/plan", file_robot.dump()), 400, "built-in robots");
}

TEST(StudioApi, ErrorSectionsComeFromTheLocation) {
  // An object's field: objects.1.
  json document = json::parse(defaultDocument());
  document["objects"].push_back(
      {{"name", "ball"}, {"size", {20, -1, 20}}, {"at", {{"xyz", {0, 0, 0}}}}});
  const Response object = call("POST", "/api/plan", document.dump());
  expectError(object, 422, "objects[1].size[1]: must be > 0");
  EXPECT_EQ(parsed(object)["section"], "objects.1");
  EXPECT_EQ(parsed(object)["location"]["field"], "objects[1].size[1]");
  // A program step the planner cannot reach: program.1, from the step in the location, though
  // the sentence names a pose called "tasks[5]" (a sentence is never parsed for its place).
  const std::string program = R"(
poses:
  "tasks[5]": {xyz: [900, 0, 0]}
program:
  - movej: home
  - movej: "tasks[5]"
)";
  const Response step = call("POST", "/api/plan", program);
  EXPECT_EQ(step.status, 422) << step.body;
  const json j = parsed(step);
  expectErrorFields(j, 422);
  EXPECT_NE(j["error"].get<std::string>().find("tasks[5]"), std::string::npos) << j["error"];
  EXPECT_EQ(j["location"]["step"], 1);
  EXPECT_EQ(j["section"], "program.1");
  EXPECT_EQ(j["stage"], 1);
  EXPECT_EQ(j["stage_name"], "movej 'tasks[5]'");
  EXPECT_FALSE(j.contains("task"));
  // A YAML syntax error in the body: 400 with the line.
  const Response syntax = call("POST", "/api/plan", "tasks: [\n  - pick: [\n");
  expectError(syntax, 400, "<request>");
  EXPECT_EQ(parsed(syntax)["location"]["file"], "<request>");
  EXPECT_GT(parsed(syntax)["location"]["line"].get<int>(), 0);
  // The server's own errors: bad input, no place.
  const Response route = call("GET", "/api/nope");
  EXPECT_EQ(parsed(route)["kind"], "bad_input");
  EXPECT_EQ(parsed(route)["location"], json::object());
}

TEST(StudioApi, SectionOfReadsTheLocationFields) {
  ErrorLocation at;
  EXPECT_EQ(sectionOf(at), "");
  at.field = "tasks[12].place.xyz[1]";
  EXPECT_EQ(sectionOf(at), "tasks.12");
  at.field = "objects[1]";
  EXPECT_EQ(sectionOf(at), "objects.1");
  at.field = "program[2].movel";
  EXPECT_EQ(sectionOf(at), "program.2");
  at.field = "tasks";  // the list itself
  EXPECT_EQ(sectionOf(at), "");
  at.field = "poses.tasks[3]";
  EXPECT_EQ(sectionOf(at), "");
  at.task = 3;  // the planner's task, when no field says more
  EXPECT_EQ(sectionOf(at), "tasks.3");
  at.field = "objects[0].at";
  EXPECT_EQ(sectionOf(at), "objects.0");
  at = ErrorLocation{};
  at.step = 4;
  EXPECT_EQ(sectionOf(at), "program.4");
}

TEST(StudioApi, PlanCsvEqualsTheLibrarysCsv) {
  const Response response = call("POST", "/api/plan/csv", "{}");
  ASSERT_EQ(response.status, 200);
  EXPECT_EQ(response.content_type, "text/csv");
  const Plan plan = *planTaskText("", "<default program>");
  EXPECT_EQ(response.body, *planToCsv(plan));
  expectError(call("POST", "/api/plan/csv", "{\"tasks\": 3}"), 422, "tasks");
}

TEST(StudioApi, Simulate) {
  const Response response = call("POST", "/api/simulate", "");
  ASSERT_EQ(response.status, 200) << response.body.substr(0, 500);
  const json j = parsed(response);
  EXPECT_EQ(j["ok"], true);
  EXPECT_GT(j["cycle_time_s"].get<double>(), 0.0);
  EXPECT_FALSE(j["run"]["events"].empty());
  EXPECT_EQ(j["run"]["objects"][0]["name"], "cube");
  // The cube ends at the place pose (0, 170, 0) mm.
  EXPECT_NEAR(j["run"]["objects"][0]["final_pose"]["position"][1].get<double>(), 0.170, 1e-3);
  expectError(call("POST", "/api/simulate", "{\"objects\": 1}"), 422, "objects");
}

TEST(StudioApi, TaskYamlRoundTrip) {
  const std::string document = defaultDocument();
  const Response yaml = call("POST", "/api/task/yaml", document);
  ASSERT_EQ(yaml.status, 200);
  const std::string text = parsed(yaml)["yaml"];
  EXPECT_NE(text.find("robot: seed6r"), std::string::npos) << text;
  EXPECT_NE(text.find("xyz: [0, 170, 0]"), std::string::npos) << text;
  // The YAML reads back to the same document and plans to the same cycle.
  const Response back = call("POST", "/api/task/parse", text);
  ASSERT_EQ(back.status, 200);
  EXPECT_EQ(parsed(back)["document"], json::parse(document));
  EXPECT_EQ(parsed(back)["valid"], true);
  EXPECT_DOUBLE_EQ(cycleTime(text), cycleTime(document));
  // Parse keeps an invalid task's document, says why it is invalid.
  const json invalid = parsed(call("POST", "/api/task/parse", "objects: []\ntasks: [{pick: x}]\n"));
  EXPECT_EQ(invalid["valid"], false);
  EXPECT_TRUE(invalid["message"].is_string());
  EXPECT_EQ(invalid["kind"], "bad_input");
  EXPECT_EQ(invalid["location"]["line"], 2);
  EXPECT_EQ(invalid["location"]["field"], "tasks[0].pick");
  EXPECT_EQ(invalid["section"], "tasks.0");
  expectError(call("POST", "/api/task/parse", ""), 400, "empty");
  expectError(call("POST", "/api/task/parse", "a: [1,"), 400, "<request>");
  expectError(call("POST", "/api/task/yaml", "[1]"), 400, "must be an object");
}

TEST(StudioApi, YamlJsonScalars) {
  const auto j = *yamlToJson("a: 1\nb: 1.5\nc: 'x'\nd: true\ne: ~\nf: [1, -2e3]\ng: \"12\"\n", "t");
  EXPECT_EQ(j["a"], 1);
  EXPECT_EQ(j["b"], 1.5);
  EXPECT_EQ(j["c"], "x");
  EXPECT_EQ(j["d"], true);
  EXPECT_TRUE(j["e"].is_null());
  EXPECT_EQ(j["f"][1], -2000.0);
  EXPECT_EQ(j["g"], "12");
  const std::string text = jsonToYaml(j);
  EXPECT_EQ(*yamlToJson(text, "t"), j) << text;
}

TEST(StudioApi, StartupTaskFile) {
  const auto dir = std::filesystem::temp_directory_path() / "pickplace_studio_task";
  std::filesystem::create_directories(dir);
  const auto file = dir / "cell.yaml";
  std::string text(defaultTaskYaml());
  text.replace(text.find("[0, 170, 0]"), 11, "[0, 160, 0]");
  std::ofstream(file) << text;
  StudioConfig config;
  config.task_file = file.string();
  auto with_task = Studio::create(config);
  ASSERT_TRUE(with_task) << with_task.error().message;
  Request request;
  request.path = "/api/task";
  const json task = json::parse(with_task->handle(request).body);
  EXPECT_EQ(task["source"], file.string());
  EXPECT_EQ(task["document"]["tasks"][0]["place"]["xyz"][1], 160);
  // An invalid task file is refused at start-up with its line.
  std::ofstream(dir / "bad.yaml") << "objects: []\ntasks:\n  - pick: nothing\n";
  config.task_file = (dir / "bad.yaml").string();
  auto bad = Studio::create(config);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("bad.yaml:3"), std::string::npos) << bad.error().message;
  config.task_file = (dir / "missing.yaml").string();
  EXPECT_FALSE(Studio::create(config));
  std::filesystem::remove_all(dir);
}

// ------------------------------------------------------------------ static files

TEST(StudioStatic, BundlePaths) {
  EXPECT_EQ(bundlePath("/"), "index.html");
  EXPECT_EQ(bundlePath("/app.js"), "app.js");
  EXPECT_EQ(bundlePath("/a/./b.css"), "a/b.css");
  EXPECT_EQ(bundlePath("//app.js"), "app.js");
  EXPECT_EQ(bundlePath("/sub/"), "sub/index.html");
  EXPECT_EQ(bundlePath("/../etc/passwd"), "");
  EXPECT_EQ(bundlePath("/a/../../x"), "");
  EXPECT_EQ(bundlePath("/a/.."), "");
  EXPECT_EQ(bundlePath("/a\\..\\b"), "");
  EXPECT_EQ(bundlePath(std::string("/a\0b", 4)), "");
  EXPECT_EQ(bundlePath("/C:/x"), "");
  EXPECT_EQ(bundlePath("relative"), "");
  EXPECT_EQ(mimeType("index.html"), "text/html; charset=utf-8");
  EXPECT_EQ(mimeType("app.js"), "text/javascript; charset=utf-8");
  EXPECT_EQ(mimeType("app.css"), "text/css; charset=utf-8");
  EXPECT_EQ(mimeType("x.bin"), "application/octet-stream");
}

TEST(StudioStatic, EmbeddedBundleServesAPage) {
  const Response index = call("GET", "/");
  ASSERT_EQ(index.status, 200);
  EXPECT_EQ(index.content_type, "text/html; charset=utf-8");
  EXPECT_NE(index.body.find("pickplace studio"), std::string::npos);
  expectError(call("GET", "/no-such-file.js"), 404, "no file");
  expectError(call("GET", "/../../etc/passwd"), 404, "no file");
}

TEST(StudioStatic, WebRootCannotBeEscaped) {
  namespace fs = std::filesystem;
  const fs::path base = fs::temp_directory_path() / "pickplace_studio_static";
  fs::remove_all(base);
  fs::create_directories(base / "root" / "sub");
  std::ofstream(base / "root" / "index.html") << "<html>from disk</html>";
  std::ofstream(base / "root" / "sub" / "a.css") << "body{}";
  std::ofstream(base / "secret.txt") << "secret";
  fs::create_symlink(base / "secret.txt", base / "root" / "link.txt");
  StudioConfig config;
  config.web_root = (base / "root").string();
  const Studio disk = *Studio::create(config);
  auto get = [&](const std::string& path) {
    Request request;
    request.path = path;
    return disk.handle(request);
  };
  EXPECT_EQ(get("/").body, "<html>from disk</html>");
  EXPECT_EQ(get("/sub/a.css").body, "body{}");
  EXPECT_EQ(get("/sub/a.css").content_type, "text/css; charset=utf-8");
  EXPECT_EQ(get("/../secret.txt").status, 404);
  EXPECT_EQ(get("/sub/../../secret.txt").status, 404);
  EXPECT_EQ(get("/link.txt").status, 404);  // a symlink out of the root
  EXPECT_EQ(get("/sub").status, 404);       // a folder is not a file
  EXPECT_EQ(get("/missing.js").status, 404);
  config.web_root = (base / "nope").string();
  EXPECT_FALSE(Studio::create(config));
  fs::remove_all(base);
}

// ------------------------------------------------------------------ the real server

TEST(StudioServer, ServesOverHttpWithJsonErrors) {
  StudioConfig config;
  config.max_body_bytes = 4096;
  const Studio small = *Studio::create(config);
  Server server(small, ServerOptions{"127.0.0.1", 0, false, 2});
  ASSERT_TRUE(server.bind());
  ASSERT_GT(server.port(), 0);
  // A second server on the same port is refused (no SO_REUSEPORT sharing).
  Server second(small, ServerOptions{"127.0.0.1", server.port(), false, 1});
  const auto refused = second.bind();
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("cannot listen on 127.0.0.1:"), std::string::npos);
  std::thread thread([&] { server.run(); });
  httplib::Client client("127.0.0.1", server.port());
  client.set_connection_timeout(5);
  client.set_read_timeout(20);
  // Wait until it accepts connections (bounded by count, not by time).
  auto health = client.Get("/api/health");
  for (int attempt = 0; attempt < 200 && !health; ++attempt) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    health = client.Get("/api/health");
  }
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  EXPECT_EQ(json::parse(health->body)["ok"], true);

  auto fk = client.Post("/api/fk", R"({"q": [0, 0, 0, 0, 0, 0]})", "application/json");
  ASSERT_TRUE(fk);
  EXPECT_EQ(fk->status, 200);
  EXPECT_NEAR(json::parse(fk->body)["position"][2].get<double>(), 0.34, 1e-12);

  auto plan = client.Post("/api/plan", "", "application/json");
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->status, 200);
  EXPECT_GT(json::parse(plan->body)["cycle_time_s"].get<double>(), 0.0);

  // httplib refuses the body before the handler runs; the answer is still JSON.
  auto big = client.Post("/api/fk", std::string(10000, ' '), "application/json");
  ASSERT_TRUE(big);
  EXPECT_EQ(big->status, 413);
  EXPECT_EQ(json::parse(big->body)["status"], 413);
  expectErrorFields(json::parse(big->body), 413);

  auto missing = client.Get("/api/none");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
  EXPECT_EQ(json::parse(missing->body)["status"], 404);
  expectErrorFields(json::parse(missing->body), 404);
  // The studio's own error answers keep their message (httplib's error handler leaves them).
  EXPECT_NE(json::parse(missing->body)["error"].get<std::string>().find("no API route"),
            std::string::npos)
      << missing->body;
  auto unplannable = client.Post("/api/plan", "{\"tasks\": 3}", "application/json");
  ASSERT_TRUE(unplannable);
  EXPECT_EQ(unplannable->status, 422);
  EXPECT_EQ(json::parse(unplannable->body)["stage"], "task") << unplannable->body;
  expectErrorFields(json::parse(unplannable->body), 422);
  EXPECT_EQ(json::parse(unplannable->body)["location"]["field"], "tasks");

  // Answers are never compressed, whatever the client accepts: a browser offers brotli, which
  // httplib would run at its slowest quality (137 ms for the page's plan, 1 s for app.js).
  const httplib::Headers browser = {{"Accept-Encoding", "gzip, deflate, br"}};
  auto as_the_page =
      client.Post("/api/plan?max_samples=1000&decimals=6", browser, "{}", "application/json");
  ASSERT_TRUE(as_the_page);
  EXPECT_EQ(as_the_page->status, 200);
  EXPECT_FALSE(as_the_page->has_header("Content-Encoding"));
  EXPECT_EQ(as_the_page->get_header_value("Content-Length"),
            std::to_string(as_the_page->body.size()));
  EXPECT_EQ(json::parse(as_the_page->body)["sample_decimals"], 6);
  auto script = client.Get("/app.js", browser);
  ASSERT_TRUE(script);
  EXPECT_FALSE(script->has_header("Content-Encoding"));
  auto head = client.Head("/api/health");
  ASSERT_TRUE(head);
  EXPECT_EQ(head->status, 200);
  EXPECT_TRUE(head->body.empty());

  auto escape = client.Get("/%2e%2e/%2e%2e/etc/passwd");
  ASSERT_TRUE(escape);
  EXPECT_EQ(escape->status, 404);
  EXPECT_EQ(escape->body.find("root:"), std::string::npos);

  auto page = client.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->get_header_value("Content-Type").find("text/html"), std::string::npos);

  server.stop();
  thread.join();
}

}  // namespace
}  // namespace pickplace::studio
