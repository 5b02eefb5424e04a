// Errors carry their kind and location as fields (core/error.hpp): the readers fill the file
// position and the field, the planner the task, step, stage and time. Programs read these;
// nothing parses the sentence.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "pickplace/formats/json.hpp"
#include "pickplace/formats/robot_file.hpp"
#include "pickplace/formats/task_file.hpp"
#include "pickplace/program/planner.hpp"
#include "test_helpers.hpp"

namespace pickplace {
namespace {

Error planFailure(const std::string& text) {
  auto task = parseTaskYaml(text, "cell.yaml");
  if (!task) throw std::runtime_error(task.error().message);
  auto plan = planProgram(*task);
  if (plan) throw std::runtime_error("planned although it should not");
  return plan.error();
}

TEST(Error, ReaderErrorsHaveTheFilePositionAndField) {
  auto task = parseTaskYaml(
      "objects:\n  - {name: cube, size: [20, 20, 20], at: {xyz: [170, 0, 0]}}\ntasks:\n"
      "  - {pick: cube, place: {xyz: [0, 170, 0]}, aproach: 40}\n",
      "cell.yaml");
  ASSERT_FALSE(task);
  const Error& e = task.error();
  EXPECT_EQ(e.kind, ErrorKind::BadInput);
  EXPECT_EQ(e.location.file, "cell.yaml");
  EXPECT_EQ(e.location.line, 4);
  EXPECT_GT(e.location.column, 1);
  EXPECT_EQ(e.location.field, "tasks[0].aproach");
  EXPECT_EQ(exitCodeOf(e.kind), 2);
}

TEST(Error, UnreachableTargetNamesTaskAndStage) {
  const Error e = planFailure(R"(
objects:
  - {name: cube, size: [20, 20, 20], at: {xyz: [170, 0, 0]}}
  - {name: ball, size: [20, 20, 20], at: {xyz: [150, -60, 0]}}
tasks:
  - {pick: cube, place: {xyz: [0, 170, 0]}}
  - {name: move ball, pick: ball, place: {xyz: [0, -500, 0]}}
)");
  EXPECT_EQ(e.kind, ErrorKind::Unreachable) << e.message;
  EXPECT_EQ(e.location.task, 1);
  EXPECT_EQ(e.location.step, -1);
  EXPECT_EQ(e.location.stage_name, "above place");
  EXPECT_GE(e.location.stage, 7);  // after the whole first task
  EXPECT_EQ(exitCodeOf(e.kind), 1);
  const nlohmann::json j = errorJson(e);
  EXPECT_EQ(j["kind"], "unreachable");
  EXPECT_EQ(j["location"]["task"], 1);
  EXPECT_EQ(j["location"]["stage_name"], "above place");
  EXPECT_FALSE(j["location"].contains("line"));
}

TEST(Error, ProgramStepFailuresNameTheStepAndTime) {
  const Error e = planFailure(R"(
objects:
  - {name: cube, size: [20, 20, 20], at: {xyz: [170, 0, 0]}}
table: {z: 10}
program:
  - movej: {xyz: [170, 0, 40], rpy: [180, 0, 0]}
  - movel: {xyz: [170, 0, 0], rpy: [180, 0, 0]}
)");
  EXPECT_EQ(e.kind, ErrorKind::Collision) << e.message;
  EXPECT_EQ(e.location.step, 1);
  EXPECT_EQ(e.location.task, -1);
  EXPECT_TRUE(e.location.hasTime());
  EXPECT_GT(e.location.time_s, 0);
}

std::string sourceFile(const std::string& path) {
  std::ifstream in(std::string(PICKPLACE_SOURCE_DIR) + "/" + path);
  std::stringstream text;
  text << in.rdbuf();
  if (text.str().empty()) throw std::runtime_error("cannot read " + path);
  return text.str();
}

/// Files that break one thing each: a line left out, a line doubled, a word or number of a
/// line replaced by junk, a word misspelt; and empty files.
std::vector<std::string> brokenVariants(const std::string& text) {
  static const char* kJunk[] = {"abc",
                                "-1",
                                "1e400",
                                "[1, 2]",
                                "{a: 1}",
                                "~",
                                "1001",
                                "[]",
                                "{}",
                                "home",
                                "[0, 0, 0, 0, 200, 0]",
                                "{xyz: [1, 2, 3]}"};
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  auto joined = [&](size_t at, const std::vector<std::string>& replacement) {
    std::string out;
    for (size_t i = 0; i < lines.size(); ++i) {
      for (const auto& line : i == at ? replacement : std::vector<std::string>{lines[i]}) {
        out += line + "\n";
      }
    }
    return out;
  };
  std::vector<std::string> out = {"", "# only a comment\n", "\n\n"};
  const std::regex token(R"([A-Za-z_][A-Za-z_0-9/.]*|-?[0-9][0-9.e+-]*)");
  for (size_t i = 0; i < lines.size(); ++i) {
    out.push_back(joined(i, {}));
    out.push_back(joined(i, {lines[i], lines[i]}));
    for (auto it = std::sregex_iterator(lines[i].begin(), lines[i].end(), token);
         it != std::sregex_iterator(); ++it) {
      const auto at = static_cast<size_t>(it->position());
      const auto size = static_cast<size_t>(it->length());
      for (const char* junk : kJunk) {
        out.push_back(joined(i, {std::string(lines[i]).replace(at, size, junk)}));
      }
      if (size > 2) {
        std::string misspelt = lines[i];
        std::swap(misspelt[at], misspelt[at + 1]);
        out.push_back(joined(i, {misspelt}));
      }
    }
  }
  return out;
}

/// A reader's error: bad input at a line and column of the file, the sentence starting with
/// that place and the field.
void expectPlaced(const Error& e, const std::string& file, const std::string& text) {
  EXPECT_EQ(e.kind, ErrorKind::BadInput) << e.message;
  EXPECT_EQ(e.location.file, file) << e.message;
  EXPECT_GT(e.location.line, 0) << e.message << "\nin:\n" << text;
  EXPECT_GT(e.location.column, 0) << e.message;
  std::string where = fmt::format("{}:{}:{}: ", file, e.location.line, e.location.column);
  if (!e.location.field.empty()) where += e.location.field + ": ";
  EXPECT_EQ(e.message.substr(0, where.size()), where) << e.message;
}

/// CI reads every 31st variant (so each line and word gets its turn across the files);
/// PICKPLACE_DEEP=1 reads all.
size_t variantStride() {
  return test::caseCount(10) == 10 ? 1 : 31;
}

/// Reads the broken variants of `files` with `read` (a Result); checks that every error is
/// placed in `source`; returns how many there were.
template <class Read>
int expectEveryErrorPlaced(std::initializer_list<const char*> files, const std::string& source,
                           Read read) {
  const size_t stride = variantStride();
  int errors = 0;
  for (const char* file : files) {
    const std::vector<std::string> variants = brokenVariants(sourceFile(file));
    for (size_t i = 0; i < variants.size(); i += (i < 3 ? 1 : stride)) {
      auto result = read(variants[i], source);
      if (result) continue;
      ++errors;
      expectPlaced(result.error(), source, variants[i]);
    }
  }
  return errors;
}

TEST(Error, EveryTaskFileErrorHasItsLineColumnAndField) {
  const int errors =
      expectEveryErrorPlaced({"examples/pick_place.yaml", "examples/pallet.yaml",
                              "examples/explicit_program.yaml", "examples/multi_object.yaml"},
                             "t.yaml", [](const std::string& text, const std::string& source) {
                               return parseTaskYaml(text, source);
                             });
  EXPECT_GT(errors, 50);
}

TEST(Error, EveryRobotFileErrorHasItsLineColumnAndField) {
  const int errors =
      expectEveryErrorPlaced({"robots/seed6r.yaml", "robots/puma560.yaml", "robots/ur5.yaml"},
                             "r.yaml", [](const std::string& text, const std::string& source) {
                               return parseRobotYaml(text, source);
                             });
  EXPECT_GT(errors, 50);
}

TEST(Error, EmptyFilesAndFoldersSayWhatTheyAre) {
  for (const std::string text : {"", "# nothing but a comment\n", "\n  \n"}) {
    auto task = parseTaskYaml(text, "t.yaml");
    ASSERT_FALSE(task);
    EXPECT_EQ(task.error().message, "t.yaml:1:1: the task file is empty");
    auto robot = parseRobotYaml(text, "r.yaml");
    ASSERT_FALSE(robot);
    EXPECT_EQ(robot.error().message, "r.yaml:1:1: the robot file is empty");
  }
  const std::string folder = std::filesystem::temp_directory_path().string();
  for (auto result : {loadTaskFile(folder).error(), loadRobot(folder + "/").error()}) {
    EXPECT_EQ(result.kind, ErrorKind::Io);
    EXPECT_EQ(result.location.file,
              folder + (result.message.starts_with(folder + "/:") ? "/" : ""));
    EXPECT_NE(result.message.find(": is a directory, not a file"), std::string::npos)
        << result.message;
  }
}

TEST(Error, ARobotFileThatCannotBeReadIsAnIoErrorAtTheRobotKey) {
  auto task = parseTaskYaml("# cell\nrobot: /nonexistent/arm.yaml\nprogram: [wait: 1]\n", "t.yaml");
  ASSERT_FALSE(task);
  EXPECT_EQ(task.error().kind, ErrorKind::Io) << task.error().message;
  EXPECT_EQ(task.error().location.line, 2);
  EXPECT_EQ(task.error().location.field, "robot");
  EXPECT_EQ(task.error().message.rfind("t.yaml:2:8: robot: /nonexistent/arm.yaml: cannot open", 0),
            0u)
      << task.error().message;
  // A robot file that is there but wrong is bad input, at the task file's robot key.
  auto unknown = parseTaskYaml("robot: seed7r\nprogram: [wait: 1]\n", "t.yaml");
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.error().kind, ErrorKind::BadInput);
}

TEST(Error, KindNamesAndExitCodes) {
  EXPECT_EQ(errorKindName(ErrorKind::Singularity), "singularity");
  EXPECT_EQ(exitCodeOf(ErrorKind::Io), 2);
  EXPECT_EQ(exitCodeOf(ErrorKind::Limit), 1);
  EXPECT_EQ(exitCodeOf(ErrorKind::Collision), 1);
}

}  // namespace
}  // namespace pickplace
