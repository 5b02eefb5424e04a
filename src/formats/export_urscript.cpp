// URScript (Universal Robots): one function of movej/movel/set_digital_out/sleep.
// Units are URScript's own: rad, m, s; poses p[x, y, z, rx, ry, rz] with a rotation vector.
#include <fmt/format.h>

#include "formats/export_program.hpp"

namespace pickplace::exporting {
namespace {

/// URScript's standard digital outputs (set_digital_out): 0 to 7.
constexpr int kFirstOutput = 0;
constexpr int kLastOutput = 7;

std::string pose(const Pose& X) {
  const Vector3 p = X.translation();
  const Vector3 r = rotationVector(X.linear());
  return fmt::format("p[{}, {}, {}, {}, {}, {}]", fixed(p.x(), 9), fixed(p.y(), 9), fixed(p.z(), 9),
                     fixed(r.x(), 9), fixed(r.y(), 9), fixed(r.z(), 9));
}

std::string joints(const JointVector& q) {
  std::vector<std::string> values;
  for (int i = 0; i < kDof; ++i) values.push_back(fixed(q[i], 9));
  return fmt::format("[{}]", fmt::join(values, ", "));
}

/// ", r=..." for a move that blends into the next; nothing at a fine point.
std::string blend(const Instruction& ins) {
  return ins.zone_radius > 0 ? fmt::format(", r={}", fixed(ins.zone_radius, 6)) : "";
}

}  // namespace

Result<ExportedProgram> writeUrscript(const ControllerProgram& program,
                                      const ExportOptions& options) {
  PICKPLACE_TRY(const GripperOutputs io, gripperOutputs(program.io, kFirstOutput, kLastOutput,
                                                        "URScript's set_digital_out"));
  const std::string name = sanitizedName(options.program_name, 63, "p_");
  std::string out = fmt::format("def {}():\n", name);
  std::vector<std::string> header = program.header;
  header.emplace_back(
      "units: rad, m, s; a pose is p[x, y, z, rx, ry, rz] (a rotation vector [rad]) in the "
      "robot's base frame");
  header.emplace_back(
      "movej: a, v are the planned peak acceleration [rad/s^2] and speed [rad/s] of the joint "
      "that moves farthest (UR's leading axis)");
  header.emplace_back(
      "movel: a, v are the line's planned TCP acceleration [m/s^2] and speed [m/s]");
  header.push_back(gripperLine(io, [](int n) { return fmt::format("output {}", n); }));
  header.emplace_back("the task's tool: the TCP in the flange");
  out += commentBlock(header, "  # ");
  out += fmt::format("  set_tcp({})\n", pose(program.X_ET));
  for (const Instruction& ins : program.instructions) {
    out += fmt::format("  # {}\n", ins.comment);
    switch (ins.kind) {
      case InstructionKind::Ptp:
        out += fmt::format("  movej({}, a={}, v={}{})\n", joints(ins.q),
                           fixed(ins.leading_acceleration, 9), fixed(ins.leading_velocity, 9),
                           blend(ins));
        break;
      case InstructionKind::Lin:
        if (ins.slowed) out += fmt::format("  # {}\n", kSlowedLineNote);
        out += fmt::format("  movel({}, a={}, v={}{})\n", pose(ins.X_CT),
                           fixed(ins.tcp_acceleration, 9), fixed(ins.tcp_speed, 9), blend(ins));
        break;
      case InstructionKind::GripperClose:
      case InstructionKind::GripperOpen:
        for (const OutputSwitch& s : outputSwitches(ins, io)) {
          out += fmt::format("  set_digital_out({}, {})\n", s.output, s.on ? "True" : "False");
        }
        break;
      case InstructionKind::Wait:
        break;
    }
    if (const double pause = pauseAfter(ins); pause > 0) {
      out += fmt::format("  sleep({})\n", fixed(pause, 9));
    }
  }
  out += "end\n";
  return exported(program, {{".script", std::move(out)}});
}

}  // namespace pickplace::exporting
