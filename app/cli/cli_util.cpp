#include "cli/cli_util.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/formats/atomic_file.hpp"
#include "pickplace/formats/robot_file.hpp"

namespace pickplace::cli {

void die(const std::string& message, int code) {
  std::cerr << "pickplace: " << message << "\n";
  std::cout.flush();
  std::exit(code);
}

void die(const Error& error) {
  die(error.message, exitCodeOf(error.kind));
}

namespace {
/// --tip and --mesh-path of the one command a process runs.
RobotLoadOptions& robotLoadOptions() {
  static RobotLoadOptions options;
  return options;
}
}  // namespace

void addRobotOption(CLI::App& command, std::string& robot) {
  robot = kDefaultRobot;
  command.add_option("--robot", robot, "built-in robot name or robot file (YAML, or URDF: .urdf)")
      ->capture_default_str();
  addUrdfOptions(command);
}

void addUrdfOptions(CLI::App& command) {
  RobotLoadOptions& options = robotLoadOptions();
  command.add_option("--tip", options.tip,
                     "URDF: the link the chain ends at (default: the last link of the only chain)");
  command.add_option(
      "--mesh-path", options.mesh_paths,
      "URDF: a folder to find meshes in (package:// and relative paths); repeatable");
}

const RobotLoadOptions& urdfOptions() {
  return robotLoadOptions();
}

void printWarnings(const std::vector<std::string>& warnings) {
  for (const std::string& warning : warnings)
    std::cerr << "pickplace: warning: " << warning << "\n";
}

Result<TaskFile> loadTaskWarning(const std::string& path) {
  if (path.empty()) return defaultTask();
  std::vector<std::string> warnings;
  auto task = loadTaskFile(path, &warnings);
  printWarnings(warnings);
  return task;
}

Result<RobotModel> loadRobotWarning(const std::string& name_or_file, RobotLoadOptions options) {
  std::vector<std::string> warnings;
  options.warnings = &warnings;
  auto model = loadRobot(name_or_file, options);
  printWarnings(warnings);
  return model;
}

RobotModel loadRobotOrDie(const std::string& name_or_file) {
  return orDie(loadRobotWarning(name_or_file, robotLoadOptions()));
}

std::optional<std::vector<double>> parseNumbers(const std::string& text) {
  std::string cleaned = text;
  for (char& c : cleaned) {
    if (c == ',' || c == '\t' || c == ';') c = ' ';
  }
  std::istringstream in(cleaned);
  std::vector<double> values;
  std::string token;
  while (in >> token) {
    char* end = nullptr;
    const double value = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0') return std::nullopt;
    values.push_back(value);
  }
  return values;
}

Result<std::vector<double>> parseNumberList(const std::string& text, size_t n,
                                            const std::string& what) {
  auto values = parseNumbers(text);
  if (!values) {
    return fail(fmt::format("{}: '{}' is not a list of numbers", what, quoteInput(text)));
  }
  if (values->size() != n) {
    return fail(fmt::format("{}: expected {} numbers, got {}", what, n, values->size()));
  }
  for (double v : *values) {
    if (!std::isfinite(v))
      return fail(
          fmt::format("{}: '{}' contains a value that is not finite", what, quoteInput(text)));
  }
  return *values;
}

Result<JointVector> parseJointVector(const std::string& text, double scale,
                                     const std::string& what) {
  auto values = parseNumberList(text, kDof, what);
  if (!values) return tl::unexpected(values.error());
  JointVector q;
  for (int i = 0; i < kDof; ++i) q[i] = (*values)[static_cast<size_t>(i)] * scale;
  return q;
}

std::string dumpJson(const nlohmann::json& j, int indent) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

void checkOutputsOrDie(std::initializer_list<const std::string*> paths) {
  int to_stdout = 0;
  for (const std::string* path : paths) {
    if (path->empty()) continue;
    if (*path == "-") {
      ++to_stdout;
      continue;
    }
    orDie(checkWritable(*path));
  }
  if (to_stdout > 1) die("only one output can go to stdout ('-')");
}

void writeOutput(const std::string& path, const std::string& contents) {
  if (path == "-") {
    std::cout << contents;
    std::cout.flush();
    return;
  }
  orDie(writeFileAtomically(path, contents));
}

std::string formatPose(const Pose& X) {
  std::string out;
  const auto& M = X.matrix();
  for (int r = 0; r < 3; ++r) {
    out += fmt::format("  [ {:9.6f} {:9.6f} {:9.6f} {:12.6f} ]\n", M(r, 0), M(r, 1), M(r, 2),
                       M(r, 3) * 1e3);
  }
  out += fmt::format("  [ {:9.6f} {:9.6f} {:9.6f} {:12.6f} ]   (rotation; position in mm)\n", 0.0,
                     0.0, 0.0, 1.0);
  const Vector3 p = X.translation() * 1e3;
  const Rpy rpy = rpyFromRotation(X.linear());
  out += fmt::format("position [mm]:          x {:.6f}  y {:.6f}  z {:.6f}\n", p.x(), p.y(), p.z());
  out += fmt::format("roll-pitch-yaw [deg]:   roll {:.6f}  pitch {:.6f}  yaw {:.6f}\n",
                     rpy.roll * kRadToDeg, rpy.pitch * kRadToDeg, rpy.yaw * kRadToDeg);
  return out;
}

}  // namespace pickplace::cli
