// What every YAML document passes before a reader sees it (yaml::parse, used by the task and
// robot readers and by yamlToJson): no key twice, keys are names, and the limits of
// document_limits.hpp. And the task reader's robot_lookup, with which no file is opened.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>

#include "pickplace/formats/document_limits.hpp"
#include "pickplace/formats/robot_file.hpp"
#include "pickplace/formats/task_file.hpp"
#include "pickplace/formats/yaml_json.hpp"

namespace pickplace {
namespace {

std::string taskError(const std::string& text, const TaskReadOptions& options = {}) {
  auto task = parseTaskYaml(text, "cell.yaml", options);
  return task ? "no error" : task.error().message;
}

TEST(DocumentLimits, ADuplicateKeyIsAnErrorInEveryStyle) {
  // yaml-cpp keeps both pairs and a lookup finds the first: one reader saw one, another the other.
  EXPECT_EQ(taskError("robot: ur5\nrobot: seed6r\n"),
            "cell.yaml:2:1: robot: the key is given twice (first at line 1)");
  EXPECT_EQ(taskError("objects: []\nmotion: {dt: 0.001, dt: 0.002}\n"),
            "cell.yaml:2:21: motion.dt: the key is given twice (first at line 2)");
  EXPECT_EQ(taskError("{\"robot\": \"ur5\", \"robot\": \"ur5\"}"),
            "cell.yaml:1:18: robot: the key is given twice (first at line 1)");
  EXPECT_EQ(taskError("tasks:\n  - pick: a\n    place: {xyz: [0, 0, 0]}\n    pick: b\n"),
            "cell.yaml:4:5: tasks[0].pick: the key is given twice (first at line 2)");
  // Quoted or not, the same name.
  EXPECT_NE(taskError("robot: ur5\n'robot': ur5\n").find("given twice"), std::string::npos);
  const auto robot = parseRobotYaml("name: a\nname: b\n", "arm.yaml");
  ASSERT_FALSE(robot);
  EXPECT_EQ(robot.error().message, "arm.yaml:2:1: name: the key is given twice (first at line 1)");
  EXPECT_EQ(robot.error().location.line, 2);
  EXPECT_EQ(robot.error().location.field, "name");
  const auto document = yamlToJson("a: {b: 1, b: 2}\n", "t");
  ASSERT_FALSE(document);
  EXPECT_EQ(document.error().kind, ErrorKind::BadInput);
}

TEST(DocumentLimits, KeysAreNames) {
  EXPECT_NE(taskError("? [a, b]\n: 1\n").find("a key must be a name"), std::string::npos);
  EXPECT_NE(taskError("objects:\n  - {? {x: 1}: 2}\n").find("objects[0]: a key must be a name"),
            std::string::npos);
}

TEST(DocumentLimits, DepthIsLimited) {
  const auto nested = [](std::size_t depth) {
    return "a: " + std::string(depth - 1, '[') + std::string(depth - 1, ']') + "\n";
  };
  EXPECT_TRUE(yamlToJson(nested(kMaxDocumentDepth), "t"));
  const auto deep = yamlToJson(nested(kMaxDocumentDepth + 1), "t");
  ASSERT_FALSE(deep);
  EXPECT_EQ(deep.error().kind, ErrorKind::Limit);
  EXPECT_NE(deep.error().message.find("nested more than 64 levels deep"), std::string::npos)
      << deep.error().message;
  // Past yaml-cpp's own guard (2000) the answer is the same.
  const auto deeper = parseTaskYaml(nested(100'000), "cell.yaml");
  ASSERT_FALSE(deeper);
  EXPECT_EQ(deeper.error().kind, ErrorKind::Limit);
  EXPECT_NE(deeper.error().message.find("levels deep"), std::string::npos);
}

TEST(DocumentLimits, AnAliasBombStopsAtTheValueLimit) {
  std::string bomb = "a: &a [x, x, x, x, x, x, x, x, x]\n";
  for (char c = 'b'; c <= 'i'; ++c) {
    bomb += fmt::format("{0}: &{0} [*{1},*{1},*{1},*{1},*{1},*{1},*{1},*{1},*{1}]\n", c,
                        static_cast<char>(c - 1));
  }
  for (const auto& error :
       {parseTaskYaml(bomb, "cell.yaml").error(), parseRobotYaml(bomb, "arm.yaml").error(),
        yamlToJson(bomb, "t").error()}) {
    EXPECT_EQ(error.kind, ErrorKind::Limit);
    EXPECT_NE(error.message.find("more than 200000 values (aliases counted each time"),
              std::string::npos)
        << error.message;
  }
  // A few aliases are fine.
  EXPECT_TRUE(yamlToJson("a: &p [1, 2, 3]\nb: *p\nc: *p\n", "t"));
}

TEST(DocumentLimits, ARobotLookupIsAskedByTheNameReadAndNoFileIsOpened) {
  namespace fs = std::filesystem;
  const fs::path fifo = fs::temp_directory_path() / fmt::format("pp_lookup_fifo_{}", ::getpid());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::vector<std::string> asked;
  TaskReadOptions options;
  options.robot_lookup = [&](const std::string& name) -> Result<RobotModel> {
    asked.push_back(name);
    if (name == "mine") return loadRobot("seed6r");
    return fail("not allowed here");
  };
  // Would block forever if the reader opened the FIFO.
  EXPECT_EQ(taskError(fmt::format("robot: {}\n", fifo.string()), options),
            "cell.yaml:1:8: robot: not allowed here");
  std::string text(defaultTaskYaml());
  const auto at = text.find("robot: seed6r");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 13, "robot: mine");
  const auto task = parseTaskYaml(text, "cell.yaml", options);
  ASSERT_TRUE(task) << task.error().message;
  EXPECT_EQ(task->robot.name(), "seed6r");
  EXPECT_EQ(asked, (std::vector<std::string>{fifo.string(), "mine"}));
  fs::remove(fifo);
}

}  // namespace
}  // namespace pickplace
