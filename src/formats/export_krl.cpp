// KUKA KRL: NAME.src (the motion program) and NAME.dat (its data list: the tool, every target).
// Units are KRL's own: mm, deg (A, B, C: Z, Y', X'' angles), $VEL.CP m/s, $ACC.CP m/s^2,
// $VEL_AXIS/$ACC_AXIS whole percent of the axis limits.
#include <fmt/format.h>

#include <cmath>

#include "formats/export_program.hpp"
#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"

namespace pickplace::exporting {
namespace {

/// KRL's digital outputs $OUT[1] .. $OUT[4096].
constexpr int kFirstOutput = 1;
constexpr int kLastOutput = 4096;
/// KRL names: at most 24 characters.
constexpr std::size_t kMaxName = 24;
constexpr const char* kNoExternalAxes = "E1 0,E2 0,E3 0,E4 0,E5 0,E6 0";

/// A KRL FRAME/E6POS body: X, Y, Z [mm], A, B, C [deg] with R = Rz(A) Ry(B) Rx(C).
std::string frame(const Pose& X) {
  const Vector3 p = X.translation() * 1e3;
  const Rpy rpy = rpyFromRotation(X.linear());
  return fmt::format("X {},Y {},Z {},A {},B {},C {}", fixed(p.x()), fixed(p.y()), fixed(p.z()),
                     fixed(rpy.yaw * kRadToDeg), fixed(rpy.pitch * kRadToDeg),
                     fixed(rpy.roll * kRadToDeg));
}

std::string axes(const JointVector& q) {
  std::string out;
  for (int i = 0; i < kDof; ++i) {
    out += fmt::format("{}A{} {}", i > 0 ? "," : "", i + 1, fixed(q[i] * kRadToDeg));
  }
  return out;
}

/// A fraction as KRL's whole percent (1..100), saying so when the plan's value is not whole.
int percent(double fraction) {
  return std::clamp(static_cast<int>(std::lround(100 * fraction)), 1, 100);
}

/// Appends `block` unless it is in force already (KRL's variables keep their values).
void setIfChanged(std::string& out, std::string& in_force, std::string block) {
  if (block == in_force) return;
  out += block;
  in_force = std::move(block);
}

std::string axisLimits(double speed_fraction) {
  std::string out;
  const int vel = percent(speed_fraction);
  const int acc = percent(speed_fraction * speed_fraction);
  if (std::abs(100 * speed_fraction - vel) > 1e-9 ||
      std::abs(100 * speed_fraction * speed_fraction - acc) > 1e-9) {
    out += fmt::format(
        "; the plan's joint speed is {} % and acceleration {} % of the limits: KRL takes whole "
        "percent\n",
        fixed(100 * speed_fraction), fixed(100 * speed_fraction * speed_fraction));
  }
  for (int i = 1; i <= kDof; ++i) out += fmt::format("$VEL_AXIS[{}] = {}\n", i, vel);
  for (int i = 1; i <= kDof; ++i) out += fmt::format("$ACC_AXIS[{}] = {}\n", i, acc);
  return out;
}

std::string pathLimits(const Instruction& ins) {
  const std::string ori = fixed(ins.rotation_speed * kRadToDeg);
  const std::string ori_acc = fixed(ins.rotation_acceleration * kRadToDeg);
  return fmt::format(
      "$VEL.CP = {}\n$ACC.CP = {}\n$VEL.ORI1 = {}\n$VEL.ORI2 = {}\n$ACC.ORI1 = {}\n$ACC.ORI2 = "
      "{}\n",
      fixed(ins.tcp_speed, 9), fixed(ins.tcp_acceleration, 9), ori, ori, ori_acc, ori_acc);
}

/// " C_DIS" after the move (with $APO.CDIS set before it) when it blends; nothing at an exact
/// stop. C_DIS serves PTP too (KSS 8 writes it for PTP); C_PTP would take a percentage.
std::string approximation(const Instruction& ins, std::string& out) {
  if (!(ins.zone_radius > 0)) return "";
  out += fmt::format("$APO.CDIS = {}\n", fixed(ins.zone_radius * 1e3));
  return " C_DIS";
}

std::string fileHeader() {
  return "&ACCESS RVP\n&REL 1\n";
}

}  // namespace

Result<ExportedProgram> writeKrl(const ControllerProgram& program, const ExportOptions& options) {
  if (!isIdentifier(options.program_name, kMaxName)) {
    return fail(fmt::format(
        "'{}' cannot name a KRL program: KUKA wants the file's name as the program's, made of "
        "letters, digits and '_', at most {} characters, not starting with a digit",
        options.program_name, kMaxName));
  }
  PICKPLACE_TRY(const GripperOutputs io,
                gripperOutputs(program.io, kFirstOutput, kLastOutput, "KRL's $OUT"));
  const std::string& name = options.program_name;
  const char* tool = "TPICKPLACE";
  std::string dat = fileHeader() + fmt::format("DEFDAT {}\n", name);
  std::string src = fileHeader() + fmt::format("DEF {}( )\n", name);
  dat += commentBlock(program.header, "; ");
  std::vector<std::string> header = program.header;
  header.emplace_back(
      "units: mm, deg (A, B, C: rotations about Z, then Y, then X); $VEL.CP m/s, $ACC.CP m/s^2, "
      "$VEL.ORI deg/s, $ACC.ORI deg/s^2");
  header.emplace_back(
      "PTP: $VEL_AXIS/$ACC_AXIS are the task's speed fraction (and its square) of the axis "
      "limits, which the model's limits are taken to be");
  header.push_back(gripperLine(io, [](int n) { return fmt::format("$OUT[{}]", n); }));
  src += commentBlock(header, "; ");
  src += ";FOLD INI\nBAS (#INITMOV,0 )\n;ENDFOLD\n";
  src += "$BASE = $NULLFRAME  ; the robot's base frame ($ROBROOT taken at $WORLD)\n";
  src += fmt::format("$TOOL = {}  ; the task's tool (TCP in the flange)\n", tool);
  dat += fmt::format("DECL FRAME {}={{{}}}\n", tool, frame(program.X_ET));

  std::string axis_limits, path_limits;  // what is in force
  for (const Instruction& ins : program.instructions) {
    const std::string id = ins.stage < 0 ? "START" : fmt::format("STAGE{}", ins.stage + 1);
    src += fmt::format("; {}\n", ins.comment);
    switch (ins.kind) {
      case InstructionKind::Ptp: {
        dat += fmt::format("DECL E6AXIS X{}={{{},{}}}\n", id, axes(ins.q), kNoExternalAxes);
        setIfChanged(src, axis_limits, axisLimits(ins.joint_speed_fraction));
        const std::string apo = approximation(ins, src);
        src += fmt::format("PTP X{}{}\n", id, apo);
        break;
      }
      case InstructionKind::Lin: {
        dat += fmt::format("DECL E6POS X{}={{{},{}}}\n", id, frame(ins.X_CT), kNoExternalAxes);
        if (ins.slowed) src += fmt::format("; {}\n", kSlowedLineNote);
        setIfChanged(src, path_limits, pathLimits(ins));
        const std::string apo = approximation(ins, src);
        src += fmt::format("LIN X{}{}\n", id, apo);
        break;
      }
      case InstructionKind::GripperClose:
      case InstructionKind::GripperOpen:
        for (const OutputSwitch& s : outputSwitches(ins, io)) {
          src += fmt::format("$OUT[{}] = {}\n", s.output, s.on ? "TRUE" : "FALSE");
        }
        break;
      case InstructionKind::Wait:
        break;
    }
    if (const double pause = pauseAfter(ins); pause > 0) {
      src += fmt::format("WAIT SEC {}\n", fixed(pause, 6));
    }
  }
  src += "END\n";
  dat += "ENDDAT\n";
  return exported(program, {{".src", std::move(src)}, {".dat", std::move(dat)}});
}

}  // namespace pickplace::exporting
