#pragma once
// Shared helpers of the CLI: parsing numbers from flags and stdin lines, JSON of poses,
// output to files (atomically) or stdout, and errors as exit codes.
#include <CLI/CLI.hpp>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pickplace/core/error.hpp"
#include "pickplace/core/text.hpp"
#include "pickplace/core/types.hpp"
#include "pickplace/formats/json.hpp"
#include "pickplace/formats/robot_file.hpp"
#include "pickplace/formats/task_file.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace::cli {

/// Exit codes: 1 for a failed computation (unreachable, limits, collisions, singularities), 2
/// for bad input (and files that cannot be read or written): exitCodeOf(error.kind).
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;

/// Prints "pickplace: <message>" on stderr and leaves the command with the code.
[[noreturn]] void die(const std::string& message, int code = kExitBadInput);
/// Dies with the error's message and the exit code of its kind.
[[noreturn]] void die(const Error& error);

/// Returns the value or dies with its error (the exit code of its kind).
template <class T>
T orDie(Result<T> result) {
  if (!result) die(result.error());
  if constexpr (!std::is_void_v<T>) return std::move(*result);
}

/// Adds --robot NAME|FILE (default seed6r) and the URDF options, and returns the bound string.
void addRobotOption(CLI::App& command, std::string& robot);
/// Adds --tip LINK and --mesh-path DIR (URDF robots; urdfOptions() holds them).
void addUrdfOptions(CLI::App& command);
const RobotLoadOptions& urdfOptions();
/// Prints each warning of a reader on stderr ("pickplace: warning: ...").
void printWarnings(const std::vector<std::string>& warnings);

/// A task file (no path: the default program), its robot file's warnings on stderr.
Result<TaskFile> loadTaskWarning(const std::string& path);

/// A robot (built-in name or file) read with `options`, its reader's warnings on stderr.
Result<RobotModel> loadRobotWarning(const std::string& name_or_file, RobotLoadOptions options);

/// The robot (built-in name or file, with --tip and --mesh-path); warnings go to stderr.
RobotModel loadRobotOrDie(const std::string& name_or_file);

/// Numbers separated by commas and/or spaces; nullopt if anything else is there.
std::optional<std::vector<double>> parseNumbers(const std::string& text);
/// Exactly n numbers, or an error naming `what`.
Result<std::vector<double>> parseNumberList(const std::string& text, size_t n,
                                            const std::string& what);
Result<JointVector> parseJointVector(const std::string& text, double scale,
                                     const std::string& what);

/// JSON text that never throws: bytes that are not UTF-8 become U+FFFD.
std::string dumpJson(const nlohmann::json& j, int indent = -1);

/// Every file output asked for (empty: none; "-": stdout, at most one) can be written: checked
/// before any work, so that a command that would fail to write one fails at once and touches
/// none.
void checkOutputsOrDie(std::initializer_list<const std::string*> paths);

/// Writes to a file atomically, or to stdout when path is "-".
void writeOutput(const std::string& path, const std::string& contents);

/// Pose for people: 4x4 with the position in mm, then position [mm] and rpy [deg].
std::string formatPose(const Pose& X);

}  // namespace pickplace::cli
