// The studio's request bodies against what issue 18 found by fuzzing and by hand, through
// Studio::handle: duplicate keys (a robot file named by one key, checked by another), bodies
// nested or aliased past the limits, numbers out of range, paths a request names.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>

#include "default_studio.hpp"
#include "pickplace/formats/document_limits.hpp"
#include "studio/studio.hpp"

namespace pickplace::studio {
namespace {

using nlohmann::json;

const Studio& studio() {
  return test::defaultStudio();
}

Response post(const std::string& path, const std::string& body) {
  Request request;
  request.method = "POST";
  request.path = path;
  request.body = body;
  return studio().handle(request);
}

/// The answer is the JSON error `status` whose message holds `fragment`.
void expectError(const Response& response, int status, const std::string& fragment) {
  EXPECT_EQ(response.status, status) << response.body.substr(0, 300);
  const json j = json::parse(response.body, nullptr, false);
  ASSERT_TRUE(j.is_object() && j.contains("error")) << response.body.substr(0, 300);
  EXPECT_EQ(j["status"], status);
  EXPECT_NE(j["error"].get<std::string>().find(fragment), std::string::npos)
      << "message: " << j["error"];
}

const char* const kTaskRoutes[] = {"/api/plan", "/api/plan/csv", "/api/simulate",
                                   "/api/task/parse"};

std::string nestedJson(std::size_t depth) {
  return std::string(depth, '[') + std::string(depth, ']');
}

std::string nestedObject(std::size_t depth) {
  std::string text;
  for (std::size_t i = 0; i < depth; ++i) text += "{\"a\":";
  text += "1";
  text += std::string(depth, '}');
  return text;
}

/// 9 aliases of 9 aliases ... 9 levels deep: 427 bytes that expand to 9^9 values.
std::string aliasBomb() {
  std::string text =
      "a: &a [\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\"]\n";
  for (char c = 'b'; c <= 'i'; ++c) {
    const char p = static_cast<char>(c - 1);
    text += fmt::format("{0}: &{0} [*{1},*{1},*{1},*{1},*{1},*{1},*{1},*{1},*{1}]\n", c, p);
  }
  return text;
}

TEST(StudioSecurity, ADuplicateRobotKeyIsRefusedAndNoFileIsRead) {
  // The check used to see the last key while the reader loaded the first.
  const std::string block = "robot: /etc/shadow\nrobot: seed6r\n";
  // (A body starting with '{' is JSON; "---" makes the flow mapping YAML.)
  const std::string flow = "---\n{robot: /etc/shadow, robot: seed6r}\n";
  const std::string json_body = R"({"robot": "/etc/shadow", "robot": "seed6r"})";
  for (const char* route : kTaskRoutes) {
    SCOPED_TRACE(route);
    expectError(post(route, block), 400, "robot: the key is given twice (first at line 1)");
    expectError(post(route, flow), 400, "robot: the key is given twice");
    expectError(post(route, json_body), 400, "robot: the key is given twice");
  }
  // Deeper down, in a list: the message names the field.
  expectError(post("/api/plan", "objects:\n  - name: a\n    name: b\n"), 400,
              "objects[0].name: the key is given twice");
  expectError(post("/api/plan", "objects: [{name: a}, {name: a, name: b}]\n"), 400,
              "objects[1].name: the key is given twice");
  expectError(post("/api/plan", R"({"tasks": [{"pick": "a"}, {"pick": "a", "pick": "b"}]})"), 400,
              "tasks[1].pick: the key is given twice");
}

TEST(StudioSecurity, ARobotFileNamedByARequestIsNeverOpened) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / fmt::format("pp_fifo_{}", ::getpid());
  fs::create_directories(dir);
  const fs::path fifo = dir / "robot.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const fs::path secret = dir / "secret.yaml";
  std::ofstream(secret) << "the first line of a private file\n";
  // Opening a FIFO blocks until a writer comes: answered at all means it was not opened.
  const auto answerWithoutOpening = [&](const char* route, const std::string& body) {
    auto answer = std::async(std::launch::async, [&] { return post(route, body); });
    if (answer.wait_for(std::chrono::seconds(60)) != std::future_status::ready) {
      std::ofstream unblock(fifo);  // let the reader go, then fail
      ADD_FAILURE() << "the server opened the FIFO a request named";
    }
    return answer.get();
  };
  for (const char* route : kTaskRoutes) {
    SCOPED_TRACE(route);
    // Was: the built-in check saw the second key, the reader opened the first (and blocked).
    expectError(
        answerWithoutOpening(route, fmt::format("robot: {}\nrobot: seed6r\n", fifo.string())), 400,
        "given twice");
    const Response fifo_answer =
        answerWithoutOpening(route, fmt::format("robot: {}\n", fifo.string()));
    if (std::string(route) == "/api/task/parse") {
      EXPECT_EQ(fifo_answer.status, 200);
      EXPECT_EQ(json::parse(fifo_answer.body)["valid"], false);
      EXPECT_NE(fifo_answer.body.find("built-in robots"), std::string::npos);
    } else {
      expectError(fifo_answer, 400, "built-in robots");
    }
    const Response file_answer = post(route, fmt::format("robot: {}\n", secret.string()));
    EXPECT_EQ(file_answer.body.find("private file"), std::string::npos) << file_answer.body;
  }
  fs::remove_all(dir);
}

TEST(StudioSecurity, DeepBodiesAreRefusedWith413) {
  // 100 000 deep overflowed the stack; 10 000 deep took 5 s and answered 100 MB of YAML.
  for (const std::size_t depth : {std::size_t{10'000}, std::size_t{100'000}}) {
    SCOPED_TRACE(depth);
    for (const char* route : {"/api/task/yaml", "/api/plan", "/api/task/parse", "/api/fk"}) {
      SCOPED_TRACE(route);
      const Response answer = post(route, nestedObject(depth));
      expectError(answer, 413, fmt::format("nested more than {} levels deep", kMaxDocumentDepth));
      EXPECT_LT(answer.body.size(), 1000u);
    }
    expectError(post("/api/ik", nestedJson(depth)), 413, "levels deep");
    // YAML, flow and block style.
    expectError(post("/api/task/parse", "a: " + nestedJson(depth)), 413, "levels deep");
  }
  std::string block = "a:\n";
  for (int i = 1; i <= 80; ++i) block += std::string(static_cast<std::size_t>(2 * i), ' ') + "b:\n";
  expectError(post("/api/plan", block), 413, "levels deep");
  // Up to the limit is fine (nothing else is wrong with this body).
  EXPECT_EQ(post("/api/task/yaml", nestedObject(kMaxDocumentDepth - 1)).status, 200);
}

TEST(StudioSecurity, AnAliasBombIsRefusedWith413) {
  const std::string bomb = aliasBomb();
  EXPECT_LT(bomb.size(), 450u);
  for (const char* route : kTaskRoutes) {
    SCOPED_TRACE(route);
    expectError(post(route, bomb), 413, "aliases counted each time they are used");
  }
  // So many values without aliases, too.
  std::string many = "[0";
  for (std::size_t i = 0; i < kMaxDocumentNodes; ++i) many += ",0";
  many += "]";
  expectError(post("/api/fk", "{\"q\": " + many + "}"), 413, "values");
  expectError(post("/api/task/parse", "a: " + many), 413, "values");
}

TEST(StudioSecurity, ANumberOutOfRangeIs400NamingTheField) {
  // 1e400 answered 500 (nlohmann's number overflow escaped every handler).
  expectError(post("/api/fk", R"({"q": [0, 1e400, 0, 0, 0, 0]})"), 400, "q[1]: '1e400'");
  expectError(post("/api/ik", R"({"pose": {"position": [1e400, 0, 0]}})"), 400,
              "pose.position[0]: '1e400' is out of range");
  expectError(post("/api/plan", R"({"tasks": [{"pick": "a", "place": {"xyz": [0, -1e400]}}]})"),
              400, "tasks[0].place.xyz[1]: '-1e400' is out of range");
  expectError(post("/api/task/yaml", R"({"units": {"length": 1e400}})"), 400,
              "units.length: '1e400'");
  expectError(post("/api/task/parse", R"({"motion": {"dt": 1e999}})"), 400, "motion.dt");
  // In YAML the reader names the field too.
  const Response yaml = post("/api/plan", "motion:\n  dt: 1e400\n");
  EXPECT_EQ(yaml.status, 422) << yaml.body;
  EXPECT_NE(yaml.body.find("motion.dt"), std::string::npos) << yaml.body;
}

}  // namespace
}  // namespace pickplace::studio
