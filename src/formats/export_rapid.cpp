// ABB RAPID: one MODULE with the tool, the targets and the speeds as data, and PROC main.
// Units are RAPID's own: mm, deg, quaternions [q1 = w, q2, q3, q4], speeds mm/s and deg/s.
#include <fmt/format.h>

#include <cmath>

#include "formats/export_program.hpp"
#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"

namespace pickplace::exporting {
namespace {

/// RAPID has no numbered outputs: output n is the signal "do<n>" (define it in the I/O
/// configuration, or rename it here).
constexpr int kFirstOutput = 0;
constexpr int kLastOutput = 4096;
/// External axes that are not there.
constexpr const char* kNoExternalAxes = "[9E9, 9E9, 9E9, 9E9, 9E9, 9E9]";

std::string position(const Vector3& p) {
  return fmt::format("[{}, {}, {}]", fixed(p.x() * 1e3, 6), fixed(p.y() * 1e3, 6),
                     fixed(p.z() * 1e3, 6));
}

std::string orientation(const Rotation& R) {
  const Quaternion q = quaternionFromRotation(R);
  return fmt::format("[{}, {}, {}, {}]", fixed(q.w(), 9), fixed(q.x(), 9), fixed(q.y(), 9),
                     fixed(q.z(), 9));
}

std::string jointTarget(const JointVector& q) {
  std::vector<std::string> values;
  for (int i = 0; i < kDof; ++i) values.push_back(fixed(q[i] * kRadToDeg, 6));
  return fmt::format("[[{}], {}]", fmt::join(values, ", "), kNoExternalAxes);
}

/// ABB's confdata: the quadrants of axes 1, 4 and 6 (floor(angle / 90 deg)); cfx is left 0
/// (ConfL \Off: a line follows on from the joints of the move before it).
std::string robTarget(const Pose& X, const JointVector& q) {
  // A hair above the quadrant's start: -1e-17 deg is quadrant 0.
  const auto quadrant = [&](int i) {
    return static_cast<int>(std::floor(q[i] * kRadToDeg / 90 + 1e-9));
  };
  return fmt::format("[{}, {}, [{}, {}, {}, 0], {}]", position(X.translation()),
                     orientation(X.linear()), quadrant(0), quadrant(3), quadrant(5),
                     kNoExternalAxes);
}

/// The zonedata of a move: "fine", or a zone of its radius scaled like ABB's z10.
std::string zoneName(const Instruction& ins, const std::string& data_name, std::string& data) {
  if (!(ins.zone_radius > 0)) return "fine";
  const double r = ins.zone_radius * 1e3;
  data +=
      fmt::format("  CONST zonedata {} := [FALSE, {}, {}, {}, {}, {}, {}];\n", data_name, fixed(r),
                  fixed(1.5 * r), fixed(1.5 * r), fixed(0.15 * r), fixed(1.5 * r), fixed(0.15 * r));
  return data_name;
}

}  // namespace

Result<ExportedProgram> writeRapid(const ControllerProgram& program, const ExportOptions& options) {
  PICKPLACE_TRY(const GripperOutputs io,
                gripperOutputs(program.io, kFirstOutput, kLastOutput, "RAPID's do<n> signals"));
  const std::string module = sanitizedName(options.program_name, 32, "m");
  const char* tool = "tPickplace";
  std::string data;
  std::string body;
  data += commentBlock({"the task's tool (TCP in the flange); its load is a placeholder: the task "
                        "file has no tool mass, set it (or LoadIdentify) before running"},
                       "  ! ");
  data += fmt::format(
      "  PERS tooldata {} := [TRUE, [{}, {}], [0.001, [0, 0, 0.001], [1, 0, 0, 0], 0, 0, 0]];\n",
      tool, position(program.X_ET.translation()), orientation(program.X_ET.linear()));
  body += "    ConfL \\Off;\n";
  std::string path_limit = "PathAccLim FALSE, FALSE;\n";  // in force: none at the start
  const auto set_path_limit = [&](std::string line) {
    if (line != path_limit) body += "    " + line;
    path_limit = std::move(line);
  };
  for (const Instruction& ins : program.instructions) {
    const std::string id = ins.stage < 0 ? "Start" : fmt::format("Stage{}", ins.stage + 1);
    body += fmt::format("    ! {}\n", ins.comment);
    switch (ins.kind) {
      case InstructionKind::Ptp: {
        data += fmt::format("  CONST jointtarget j{} := {};\n", id, jointTarget(ins.q));
        const std::string zone = zoneName(ins, "z" + id, data);
        set_path_limit("PathAccLim FALSE, FALSE;\n");
        if (ins.stage < 0) {
          body += fmt::format("    MoveAbsJ j{}, v100, {}, {};\n", id, zone, tool);
        } else {
          body += fmt::format("    MoveAbsJ j{}, v1000 \\T:={}, {}, {};\n", id,
                              fixed(ins.duration, 6), zone, tool);
        }
        break;
      }
      case InstructionKind::Lin: {
        data += fmt::format("  CONST robtarget p{} := {};\n", id, robTarget(ins.X_CT, ins.q));
        data +=
            fmt::format("  CONST speeddata v{} := [{}, {}, 5000, 1000];\n", id,
                        fixed(ins.tcp_speed * 1e3, 6), fixed(ins.rotation_speed * kRadToDeg, 6));
        const std::string zone = zoneName(ins, "z" + id, data);
        if (ins.slowed) body += fmt::format("    ! {}\n", kSlowedLineNote);
        set_path_limit(fmt::format("PathAccLim TRUE \\AccMax:={}, TRUE \\DecelMax:={};\n",
                                   fixed(ins.tcp_acceleration, 6), fixed(ins.tcp_acceleration, 6)));
        body += fmt::format("    MoveL p{}, v{}, {}, {} \\WObj:=wobj0;\n", id, id, zone, tool);
        break;
      }
      case InstructionKind::GripperClose:
      case InstructionKind::GripperOpen:
        for (const OutputSwitch& s : outputSwitches(ins, io)) {
          body += fmt::format("    SetDO do{}, {};\n", s.output, s.on ? 1 : 0);
        }
        break;
      case InstructionKind::Wait:
        break;
    }
    if (const double pause = pauseAfter(ins); pause > 0) {
      body += fmt::format("    WaitTime {};\n", fixed(pause, 6));
    }
  }

  std::string out = fmt::format("MODULE {}\n", module);
  std::vector<std::string> header = program.header;
  header.emplace_back(
      "units: mm, deg; orientations are quaternions [q1 = w, q2 = x, q3 = y, q4 = z] in the "
      "robot's base frame (wobj0)");
  header.emplace_back(
      "joint moves: MoveAbsJ to the plan's joint targets, \\T the planned duration [s] (MoveJ to "
      "a robtarget would leave the arm configuration to the controller); the start at v100");
  header.emplace_back(
      "lines: MoveL with speeddata [TCP mm/s, orientation deg/s, 5000, 1000] and PathAccLim the "
      "TCP acceleration [m/s^2]");
  header.push_back(gripperLine(io, [](int n) { return fmt::format("signal do{}", n); }));
  out += commentBlock(header, "  ! ");
  out += data;
  out += "\n  PROC main()\n";
  out += body;
  out += "  ENDPROC\nENDMODULE\n";
  return exported(program, {{".mod", std::move(out)}});
}

}  // namespace pickplace::exporting
