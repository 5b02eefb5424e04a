#pragma once
// Small readers of the exported programs (URScript, RAPID, KRL), written apart from the
// exporters so the tests check the text as a controller would read it: every move with its
// target and the speeds in force, every output switched and every pause, in program order.
// SI units out (rad, m, s), whatever the language writes.
#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <numbers>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "pickplace/core/types.hpp"

namespace pickplace::test {

struct ProgramOp {
  enum class Kind { JointMove, LineMove, Output, Wait };
  Kind kind = Kind::Wait;
  JointVector q = JointVector::Zero();  ///< JointMove [rad]
  Pose X = Pose::Identity();            ///< LineMove: the TCP in the base [m]
  /// The speeds in force, by the language's own names, in SI (m/s, rad/s, s, ...):
  /// URScript "a", "v", "r"; RAPID "T", "v_tcp", "v_ori", "acc", "decel", "zone";
  /// KRL "vel_axis1".."vel_axis6", "acc_axis1".., "vel_cp", "acc_cp", "vel_ori1", "vel_ori2",
  /// "acc_ori1", "acc_ori2", "cdis" (with "approximated" 1 when the move has C_DIS).
  std::map<std::string, double> params;
  int output = -1;  ///< Output
  bool on = false;
  double seconds = 0;  ///< Wait
};

struct ReadProgram {
  std::vector<ProgramOp> ops;
  Pose tool = Pose::Identity();
  std::string comments;  ///< every comment line, joined
  std::vector<const ProgramOp*> moves() const {
    std::vector<const ProgramOp*> out;
    for (const ProgramOp& op : ops) {
      if (op.kind == ProgramOp::Kind::JointMove || op.kind == ProgramOp::Kind::LineMove) {
        out.push_back(&op);
      }
    }
    return out;
  }
};

namespace readers {

constexpr double kDeg = std::numbers::pi / 180;

inline std::vector<double> numbers(const std::string& text) {
  std::vector<double> out;
  std::string cleaned = text;
  for (char& c : cleaned) {
    if (c == ',' || c == '[' || c == ']') c = ' ';
  }
  std::istringstream in(cleaned);
  double v = 0;
  while (in >> v) out.push_back(v);
  return out;
}

inline double number(const std::string& text) {
  const auto v = numbers(text);
  if (v.size() != 1) throw std::runtime_error("not one number: " + text);
  return v[0];
}

inline JointVector joints(const std::vector<double>& v, double scale) {
  if (v.size() < 6) throw std::runtime_error("fewer than six joint values");
  JointVector q;
  for (int i = 0; i < 6; ++i) q[i] = v[static_cast<size_t>(i)] * scale;
  return q;
}

inline Pose poseFromRotationVector(const std::vector<double>& v) {
  if (v.size() != 6) throw std::runtime_error("a UR pose has six numbers");
  Pose X = Pose::Identity();
  X.translation() = Vector3(v[0], v[1], v[2]);
  const Vector3 r(v[3], v[4], v[5]);
  if (r.norm() > 0) X.linear() = Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix();
  return X;
}

/// [x, y, z] mm and [q1 = w, q2, q3, q4].
inline Pose poseFromMmQuaternion(const std::vector<double>& p, const std::vector<double>& q) {
  Pose X = Pose::Identity();
  X.translation() = Vector3(p.at(0), p.at(1), p.at(2)) * 1e-3;
  X.linear() =
      Eigen::Quaterniond(q.at(0), q.at(1), q.at(2), q.at(3)).normalized().toRotationMatrix();
  return X;
}

/// "X 1,Y 2,..." -> {"X": 1, "Y": 2, ...}.
inline std::map<std::string, double> krlAggregate(const std::string& body) {
  std::map<std::string, double> out;
  std::istringstream in(body);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::istringstream field(item);
    std::string key;
    double value = 0;
    if (field >> key >> value) out[key] = value;
  }
  return out;
}

inline Pose krlFrame(const std::map<std::string, double>& f) {
  Pose X = Pose::Identity();
  X.translation() = Vector3(f.at("X"), f.at("Y"), f.at("Z")) * 1e-3;
  X.linear() = (Eigen::AngleAxisd(f.at("A") * kDeg, Vector3::UnitZ()) *
                Eigen::AngleAxisd(f.at("B") * kDeg, Vector3::UnitY()) *
                Eigen::AngleAxisd(f.at("C") * kDeg, Vector3::UnitX()))
                   .toRotationMatrix();
  return X;
}

inline ProgramOp outputOp(int output, bool on) {
  ProgramOp op;
  op.kind = ProgramOp::Kind::Output;
  op.output = output;
  op.on = on;
  return op;
}

inline ProgramOp waitOp(double seconds) {
  ProgramOp op;
  op.kind = ProgramOp::Kind::Wait;
  op.seconds = seconds;
  return op;
}

inline std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

}  // namespace readers

inline ReadProgram readUrscript(const std::string& text) {
  using namespace readers;
  static const std::regex movej(
      R"(^movej\(\[([^\]]*)\], a=([^,]+), v=([^,\)]+)(?:, r=([^\)]+))?\)$)");
  static const std::regex movel(
      R"(^movel\(p\[([^\]]*)\], a=([^,]+), v=([^,\)]+)(?:, r=([^\)]+))?\)$)");
  static const std::regex tcp(R"(^set_tcp\(p\[([^\]]*)\]\)$)");
  static const std::regex out(R"(^set_digital_out\((\d+), (True|False)\)$)");
  static const std::regex sleep(R"(^sleep\(([^\)]+)\)$)");
  ReadProgram program;
  std::istringstream in(text);
  std::string raw;
  std::smatch m;
  while (std::getline(in, raw)) {
    const std::string line = trim(raw);
    if (line.empty() || line.starts_with("def ") || line == "end") continue;
    if (line.starts_with("#")) {
      program.comments += line + "\n";
    } else if (std::regex_match(line, m, movej) || std::regex_match(line, m, movel)) {
      ProgramOp op;
      const bool joint = line.starts_with("movej");
      op.kind = joint ? ProgramOp::Kind::JointMove : ProgramOp::Kind::LineMove;
      if (joint) {
        op.q = joints(numbers(m[1]), 1.0);
      } else {
        op.X = poseFromRotationVector(numbers(m[1]));
      }
      op.params["a"] = number(m[2]);
      op.params["v"] = number(m[3]);
      op.params["r"] = m[4].matched ? number(m[4]) : 0.0;
      program.ops.push_back(op);
    } else if (std::regex_match(line, m, tcp)) {
      program.tool = poseFromRotationVector(numbers(m[1]));
    } else if (std::regex_match(line, m, out)) {
      program.ops.push_back(outputOp(std::stoi(m[1]), m[2] == "True"));
    } else if (std::regex_match(line, m, sleep)) {
      program.ops.push_back(waitOp(number(m[1])));
    } else {
      throw std::runtime_error("URScript line not understood: " + line);
    }
  }
  return program;
}

inline ReadProgram readRapid(const std::string& text) {
  using namespace readers;
  static const std::regex jointtarget(
      R"(^CONST jointtarget (\w+) := \[\[([^\]]*)\], \[[^\]]*\]\];$)");
  static const std::regex robtarget(
      R"(^CONST robtarget (\w+) := \[\[([^\]]*)\], \[([^\]]*)\], \[([^\]]*)\], \[[^\]]*\]\];$)");
  static const std::regex speeddata(R"(^CONST speeddata (\w+) := \[([^\]]*)\];$)");
  static const std::regex zonedata(R"(^CONST zonedata (\w+) := \[FALSE, ([^\]]*)\];$)");
  static const std::regex tooldata(
      R"(^PERS tooldata (\w+) := \[TRUE, \[\[([^\]]*)\], \[([^\]]*)\]\], .*\];$)");
  static const std::regex moveabsj(R"(^MoveAbsJ (\w+), (\w+)(?: \\T:=([^,]+))?, (\w+), (\w+);$)");
  static const std::regex movel(R"(^MoveL (\w+), (\w+), (\w+), (\w+) \\WObj:=wobj0;$)");
  static const std::regex accel(
      R"(^PathAccLim TRUE \\AccMax:=([^,]+), TRUE \\DecelMax:=([^;]+);$)");
  static const std::regex setdo(R"(^SetDO do(\d+), ([01]);$)");
  static const std::regex wait(R"(^WaitTime ([^;]+);$)");
  ReadProgram program;
  std::map<std::string, JointVector> jt;
  std::map<std::string, Pose> rt;
  std::map<std::string, std::vector<double>> speeds, zones;
  std::string tool_name;
  double acc = 0, decel = 0;
  std::istringstream in(text);
  std::string raw;
  std::smatch m;
  while (std::getline(in, raw)) {
    const std::string line = trim(raw);
    if (line.empty() || line.starts_with("MODULE") || line == "ENDMODULE" ||
        line == "PROC main()" || line == "ENDPROC" || line == "ConfL \\Off;") {
      continue;
    }
    if (line.starts_with("!")) {
      program.comments += line + "\n";
    } else if (std::regex_match(line, m, jointtarget)) {
      jt[m[1]] = joints(numbers(m[2]), kDeg);
    } else if (std::regex_match(line, m, robtarget)) {
      rt[m[1]] = poseFromMmQuaternion(numbers(m[2]), numbers(m[3]));
    } else if (std::regex_match(line, m, speeddata)) {
      speeds[m[1]] = numbers(m[2]);
    } else if (std::regex_match(line, m, zonedata)) {
      zones[m[1]] = numbers(m[2]);
    } else if (std::regex_match(line, m, tooldata)) {
      tool_name = m[1];
      program.tool = poseFromMmQuaternion(numbers(m[2]), numbers(m[3]));
    } else if (std::regex_match(line, m, accel)) {
      acc = number(m[1]);
      decel = number(m[2]);
    } else if (line == "PathAccLim FALSE, FALSE;") {
      acc = decel = 0;
    } else if (std::regex_match(line, m, moveabsj) || std::regex_match(line, m, movel)) {
      const bool joint = line.starts_with("MoveAbsJ");
      const std::string zone = joint ? m[4].str() : m[3].str();
      const std::string tool = joint ? m[5].str() : m[4].str();
      if (tool != tool_name) throw std::runtime_error("a move with another tool: " + line);
      ProgramOp op;
      op.kind = joint ? ProgramOp::Kind::JointMove : ProgramOp::Kind::LineMove;
      if (joint) {
        op.q = jt.at(m[1]);
        if (m[3].matched) op.params["T"] = number(m[3]);
      } else {
        op.X = rt.at(m[1]);
        const auto& s = speeds.at(m[2]);
        op.params["v_tcp"] = s.at(0) * 1e-3;
        op.params["v_ori"] = s.at(1) * kDeg;
        op.params["acc"] = acc;
        op.params["decel"] = decel;
      }
      op.params["zone"] = zone == "fine" ? 0.0 : zones.at(zone).at(0) * 1e-3;
      program.ops.push_back(op);
    } else if (std::regex_match(line, m, setdo)) {
      program.ops.push_back(outputOp(std::stoi(m[1]), m[2] == "1"));
    } else if (std::regex_match(line, m, wait)) {
      program.ops.push_back(waitOp(number(m[1])));
    } else {
      throw std::runtime_error("RAPID line not understood: " + line);
    }
  }
  return program;
}

inline ReadProgram readKrl(const std::string& src, const std::string& dat) {
  using namespace readers;
  static const std::regex decl(R"(^DECL (E6AXIS|E6POS|FRAME) (\w+)=\{(.*)\}$)");
  static const std::regex assign(R"(^\$([A-Z_]+)(?:\[(\d+)\]|\.([A-Z0-9]+))? = (.+?)(?:\s+;.*)?$)");
  static const std::regex move(R"(^(PTP|LIN) (\w+)( C_DIS)?$)");
  static const std::regex wait(R"(^WAIT SEC (.+)$)");
  ReadProgram program;
  std::map<std::string, JointVector> axes;
  std::map<std::string, Pose> frames;
  std::istringstream data(dat);
  std::string raw;
  std::smatch m;
  while (std::getline(data, raw)) {
    const std::string line = trim(raw);
    if (!std::regex_match(line, m, decl)) continue;
    const auto agg = krlAggregate(m[3]);
    if (m[1] == "E6AXIS") {
      JointVector q;
      // The names written out: "A" + std::to_string(i) trips g++ 12's -Wrestrict at -O3.
      static const char* const kAxes[] = {"A1", "A2", "A3", "A4", "A5", "A6"};
      for (int i = 0; i < 6; ++i) q[i] = agg.at(kAxes[i]) * kDeg;
      axes[m[2]] = q;
    } else {
      frames[m[2]] = krlFrame(agg);
    }
  }
  std::map<std::string, double> state;  // the variables in force, SI
  std::istringstream in(src);
  while (std::getline(in, raw)) {
    const std::string line = trim(raw);
    if (line.empty() || line.starts_with("&") || line.starts_with("DEF ") || line == "END" ||
        line.starts_with("BAS (")) {
      continue;
    }
    if (line.starts_with(";")) {
      program.comments += line + "\n";
    } else if (std::regex_match(line, m, assign)) {
      const std::string var = m[1];
      const std::string value = readers::trim(m[4]);
      if (var == "OUT") {
        program.ops.push_back(outputOp(std::stoi(m[2]), value == "TRUE"));
      } else if (var == "TOOL") {
        program.tool = frames.at(value);
      } else if (var == "BASE") {
        if (value != "$NULLFRAME") throw std::runtime_error("another base: " + line);
      } else if (var == "VEL_AXIS" || var == "ACC_AXIS") {
        state[(var == "VEL_AXIS" ? "vel_axis" : "acc_axis") + m[2].str()] = number(value) / 100;
      } else if (var == "VEL" || var == "ACC") {
        const std::string sub = m[3];
        const std::string key =
            (var == "VEL" ? "vel_" : "acc_") + std::string(sub == "CP"     ? "cp"
                                                           : sub == "ORI1" ? "ori1"
                                                                           : "ori2");
        state[key] = number(value) * (sub == "CP" ? 1.0 : kDeg);
      } else if (var == "APO") {
        state["cdis"] = number(value) * 1e-3;
      } else {
        throw std::runtime_error("KRL assignment not understood: " + line);
      }
    } else if (std::regex_match(line, m, move)) {
      ProgramOp op;
      const bool joint = m[1] == "PTP";
      op.kind = joint ? ProgramOp::Kind::JointMove : ProgramOp::Kind::LineMove;
      if (joint) {
        op.q = axes.at(m[2]);
      } else {
        op.X = frames.at(m[2]);
      }
      op.params = state;
      op.params["approximated"] = m[3].matched ? 1.0 : 0.0;
      program.ops.push_back(op);
    } else if (std::regex_match(line, m, wait)) {
      program.ops.push_back(waitOp(number(m[1])));
    } else {
      throw std::runtime_error("KRL line not understood: " + line);
    }
  }
  return program;
}

}  // namespace pickplace::test
