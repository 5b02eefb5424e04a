#pragma once
// Programs out: a planned cycle as a program for the robot's own controller (docs/export.md).
//   urscript         Universal Robots: movej/movel, set_digital_out, sleep (one .script)
//   rapid            ABB: a MODULE with jointtarget/robtarget data, MoveAbsJ/MoveL (one .mod)
//   krl              KUKA: NAME.src (PTP/LIN, $VEL/$ACC) and NAME.dat (E6AXIS/E6POS, the tool)
//   jointtrajectory  ROS trajectory_msgs/JointTrajectory as JSON, every sample of the plan
// Every target is the plan's own stage end (joints for joint moves, the TCP with the task's tool
// for lines) in the controller's joint convention and base frame when the robot file records
// them (`controllers:`, docs/robot-file.md); otherwise in the model's own convention, and the
// program's header (and ExportedProgram::notes) say so.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pickplace/core/error.hpp"
#include "pickplace/program/planner.hpp"

namespace pickplace {

enum class ExportFormat : std::uint8_t { Urscript, Rapid, Krl, JointTrajectory };

/// "urscript", "rapid", "krl", "jointtrajectory": the formats in that order.
inline constexpr std::array<std::string_view, 4> kExportFormatNames = {"urscript", "rapid", "krl",
                                                                       "jointtrajectory"};
std::string_view exportFormatName(ExportFormat format);
std::optional<ExportFormat> parseExportFormat(std::string_view name);

struct ExportOptions {
  /// The program's name: URScript's def, RAPID's MODULE, KRL's DEF and DEFDAT. KRL wants it to
  /// be the file's name and a KRL name (letters, digits, '_', at most 24, no leading digit),
  /// else an error; URScript and RAPID replace what their names cannot hold by '_'.
  std::string program_name = "pickplace";
};

struct ExportedFile {
  std::string extension;  ///< ".script", ".mod", ".src", ".dat", ".json"
  std::string text;
};

struct ExportedProgram {
  std::vector<ExportedFile> files;  ///< krl: .src, then .dat; every other format one file
  /// Whether the robot file records this controller's joint convention (else the model's).
  bool convention_known = false;
  /// Sentences for people, e.g. that the convention is the model's own (also in the header).
  std::vector<std::string> notes;
};

/// The plan as a program. Errors (bad input): a program name KRL cannot hold, a gripper output
/// the controller does not have (URScript's set_digital_out takes 0..7, KRL's $OUT 1..4096).
Result<ExportedProgram> exportProgram(const Plan& plan, ExportFormat format,
                                      const ExportOptions& options = {});

}  // namespace pickplace
