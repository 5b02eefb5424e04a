#pragma once
// The plan as a list of controller instructions, in the controller's joint convention and base
// frame: what every exporter writes, each in its own language (export_urscript.cpp,
// export_rapid.cpp, export_krl.cpp, export_joint_trajectory.cpp). Private to src/formats.
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pickplace/formats/export.hpp"
#include "pickplace/robot/controller_convention.hpp"

namespace pickplace::exporting {

enum class InstructionKind : std::uint8_t { Ptp, Lin, GripperClose, GripperOpen, Wait };

struct Instruction {
  InstructionKind kind = InstructionKind::Wait;
  int stage = -1;       ///< index into Plan::stages; -1: the move to the plan's start
  std::string comment;  ///< "stage 2: approach pick (lin, 0.600 s), task 1 (pick cube)"
  double duration = 0;  ///< s as planned; 0 for the move to the start (not planned)
  /// ptp, lin: the stage's end joints in the controller's convention [rad].
  JointVector q = JointVector::Zero();
  /// ptp, lin: the stage's end TCP (the task's tool) in the controller's base frame [m].
  Pose X_CT = Pose::Identity();
  // ptp
  double joint_speed_fraction = 0;  ///< the move's override of the joint limits, (0, 1]
  double leading_velocity = 0;      ///< rad/s: planned peak |qd| of the joint moving farthest
  double leading_acceleration = 0;  ///< rad/s^2: that joint's planned peak |qdd|
  // lin: the limits the line was planned with
  double tcp_speed = 0;              ///< m/s
  double tcp_acceleration = 0;       ///< m/s^2
  double rotation_speed = 0;         ///< rad/s
  double rotation_acceleration = 0;  ///< rad/s^2
  bool slowed = false;               ///< the plan slowed the line below its limits somewhere
  /// ptp, lin: the blend radius [m] the move ends with; 0 is a fine point (an exact stop).
  double zone_radius = 0;
};

struct ControllerProgram {
  const Plan* plan = nullptr;
  ExportFormat format = ExportFormat::Urscript;
  bool convention_known = false;
  ControllerConvention convention;       ///< the identity when unknown
  Pose X_ET = Pose::Identity();          ///< the task's tool in the controller's flange frame
  std::vector<std::string> joint_names;  ///< the controller's, else the model's
  IoSettings io;
  std::vector<Instruction> instructions;
  std::vector<std::string> header;  ///< comment lines without their comment marks
  std::vector<std::string> notes;   ///< for people (ExportedProgram::notes)
};

/// The plan in the format's convention: a joint move to the plan's start, then one instruction
/// per stage (moves of zero duration, already at their target, are left out).
ControllerProgram buildControllerProgram(const Plan& plan, ExportFormat format);

/// Comment lines: each of `lines` after `prefix` ("  # "), wrapped at spaces to at most 100
/// columns (continuations indented by two more spaces).
std::string commentBlock(const std::vector<std::string>& lines, std::string_view prefix);

/// The comment above a line the plan slows down below its limits.
inline constexpr const char* kSlowedLineNote =
    "the plan slows this line down near a singularity: the controller's own limits decide there";

/// How long the program pauses after the instruction [s]: a gripper action's planned time, a
/// wait's; 0 after moves.
double pauseAfter(const Instruction& ins);

/// The gripper's outputs as a controller numbers them.
struct GripperOutputs {
  int close = 0;
  std::optional<int> open;
};
/// io's outputs, or `first` for an unset close output; an error naming the io field when one
/// lies outside [first, last] (`what`: "URScript's set_digital_out").
Result<GripperOutputs> gripperOutputs(const IoSettings& io, int first, int last,
                                      std::string_view what);

/// One digital output switched.
struct OutputSwitch {
  int output = 0;
  bool on = false;
};
/// What a gripper instruction switches, in order: closing turns the open output (if any) off,
/// then the close output on; opening the reverse. Nothing for other instructions.
std::vector<OutputSwitch> outputSwitches(const Instruction& ins, const GripperOutputs& io);

/// The header's gripper line, the outputs named as the language names them:
/// "gripper: do0 on closes it, off opens it".
std::string gripperLine(const GripperOutputs& io, const std::function<std::string(int)>& name);

/// The export of `program` as `files`, with its convention flag and notes.
ExportedProgram exported(const ControllerProgram& program, std::vector<ExportedFile> files);

/// A name the language can hold: every character outside [A-Za-z0-9_] becomes '_', a name that does
/// not start with a letter gets `prefix` in front, and the result is cut to max_length.
std::string sanitizedName(std::string_view name, std::size_t max_length, std::string_view prefix);
/// Whether `name` is [A-Za-z_][A-Za-z0-9_]* of at most max_length characters.
bool isIdentifier(std::string_view name, std::size_t max_length);

/// `value` with `decimals` places, trailing zeros (and a bare '.') dropped, never "-0".
std::string fixed(double value, int decimals = 6);

/// The rotation vector (axis times angle [rad]) of R, as URScript's poses hold it.
Vector3 rotationVector(const Rotation& R);

// The writers (one file each).
Result<ExportedProgram> writeUrscript(const ControllerProgram& program,
                                      const ExportOptions& options);
Result<ExportedProgram> writeRapid(const ControllerProgram& program, const ExportOptions& options);
Result<ExportedProgram> writeKrl(const ControllerProgram& program, const ExportOptions& options);
Result<ExportedProgram> writeJointTrajectory(const ControllerProgram& program,
                                             const ExportOptions& options);

}  // namespace pickplace::exporting
