// Plan -> controller instructions: the part every exporter shares.
#include "formats/export_program.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <variant>

#include "pickplace/core/units.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/motion/cartesian_move.hpp"

namespace pickplace::exporting {
namespace {

/// The blend radius a stage's move ends with [m]: the zone the plan rounds it with, 0 at a
/// fine point (every writer writes Instruction::zone_radius: r=, zonedata, C_DIS).
double zoneRadius(const Plan& plan, std::size_t stage) {
  const Stage& s = plan.stages[stage];
  return s.blend ? s.zone_m : 0.0;
}

std::string_view controllerName(ExportFormat format) {
  switch (format) {
    case ExportFormat::Urscript:
      return "the Universal Robots controller (URScript)";
    case ExportFormat::Rapid:
      return "the ABB controller (RAPID)";
    case ExportFormat::Krl:
      return "the KUKA controller (KRL)";
    case ExportFormat::JointTrajectory:
      return "ROS (trajectory_msgs/JointTrajectory)";
  }
  return "";
}

std::string degreesList(const JointVector& q) {
  std::vector<std::string> values;
  for (int i = 0; i < kDof; ++i) values.push_back(fixed(q[i] * kRadToDeg, 6));
  return fmt::format("[{}]", fmt::join(values, ", "));
}

/// The segment of a stage's own move (a stage with a duration), or null: the one a quarter in,
/// since a blend takes at most half of a move, so the next one has not started yet.
const Segment* ownSegment(const Plan& plan, const Stage& stage) {
  const auto& segments = plan.trajectory.segments();
  const int index = plan.trajectory.segmentAt(stage.start_s + 0.25 * stage.duration());
  if (index < 0 || static_cast<std::size_t>(index) >= segments.size()) return nullptr;
  return &segments[static_cast<std::size_t>(index)];
}

/// The planned move of a stage with a duration: the move of that kind in its segment, or null.
template <class Move>
const Move* moveOf(const Plan& plan, const Stage& stage) {
  const Segment* segment = ownSegment(plan, stage);
  if (segment == nullptr) return nullptr;
  const auto* move = std::get_if<std::shared_ptr<const Move>>(&segment->motion);
  return move != nullptr ? move->get() : nullptr;
}

/// The joints a stage ends at as its own move planned them: at a fine point the stage's last
/// sample; where the plan blends the stage into the next one that sample is on the rounded path,
/// so the target is the end of the stage's own segment (the corner the controller rounds).
JointVector stageTarget(const Plan& plan, const Stage& stage, const TrajectorySample& last) {
  const Segment* own = stage.blend ? ownSegment(plan, stage) : nullptr;
  return own != nullptr ? own->at(own->duration).q : last.q;
}

/// UR's movej runs one trapezoid on the joint that moves farthest (its leading axis) and scales
/// the others to it: that joint's planned peak speed and acceleration.
void setLeadingJoint(const JointMove& move, Instruction& out) {
  int farthest = 0;
  double distance = -1;
  for (int i = 0; i < kDof; ++i) {
    const Profile& p = move.joints[static_cast<std::size_t>(i)];
    const double d = std::abs(p.endPosition() - p.startPosition());
    if (d > distance) {
      distance = d;
      farthest = i;
    }
  }
  const ProfilePeaks peaks = move.joints[static_cast<std::size_t>(farthest)].peaks();
  out.leading_velocity = peaks.velocity;
  out.leading_acceleration = peaks.acceleration;
}

/// The same from the plan's samples of the stage: a routed path, timed as one path, has no
/// profile per joint.
void setLeadingJointFromSamples(const PlanSamples& samples, const Stage& stage, Instruction& out) {
  const auto first = static_cast<std::size_t>(stage.first_sample);
  const auto last = static_cast<std::size_t>(stage.last_sample);
  Eigen::Index farthest = 0;
  (samples.evaluate(last).q - samples.evaluate(first).q).cwiseAbs().maxCoeff(&farthest);
  out.leading_velocity = out.leading_acceleration = 0;
  for (std::size_t k = first; k <= last; ++k) {
    const TrajectorySample& s = samples[k];
    out.leading_velocity = std::max(out.leading_velocity, std::abs(s.qd[farthest]));
    out.leading_acceleration = std::max(out.leading_acceleration, std::abs(s.qdd[farthest]));
  }
}

/// The move to the plan's start, from wherever the arm is: not planned, so at the task's joint
/// speed with the slowest joint's limits for the leading axis.
Instruction startMove(const PlanSamples& samples, const ControllerConvention& convention,
                      const Pose& X_CW) {
  const Plan& plan = samples.plan();
  const RobotModel& robot = plan.task.robot;
  const TrajectorySample first = samples.front();
  const double s = plan.task.motion.joint.speed;
  Instruction move;
  move.kind = InstructionKind::Ptp;
  move.comment = "start: a joint move to the plan's start (home) from wherever the arm is";
  move.q = convention.toController(first.q);
  move.X_CT = X_CW * first.X_WT;
  move.joint_speed_fraction = s;
  move.leading_velocity = s * robot.maxVelocities().minCoeff();
  move.leading_acceleration = s * s * robot.maxAccelerations().minCoeff();
  return move;
}

std::vector<std::string> headerLines(const ControllerProgram& program, bool all_fine) {
  const Plan& plan = *program.plan;
  const std::string& robot = plan.task.robot.name();
  const std::string format(exportFormatName(program.format));
  std::vector<std::string> lines;
  lines.push_back(
      fmt::format("written by pickplace export --format {} from {}", format, plan.task.source));
  lines.push_back(fmt::format("robot {}, {} stages, planned cycle time {:.3f} s", robot,
                              plan.stages.size(), plan.report.cycle_time_s));
  if (program.convention_known) {
    const ControllerConvention& c = program.convention;
    lines.push_back(fmt::format("joint convention: {}'s own for {}{}", robot,
                                controllerName(program.format),
                                c.source.empty() ? "" : ": " + c.source));
    lines.push_back(
        fmt::format("controller angle = sign * model angle + zero; signs [{}], "
                    "zeros {} deg",
                    fmt::join(c.sign, ", "), degreesList(c.zero)));
  } else {
    lines.push_back(fmt::format(
        "joint convention UNKNOWN: robot {} records none for {} (controllers.{} in its "
        "robot file, docs/robot-file.md), so the joint values, base and flange frames here are "
        "the model's own (its DH zero positions and joint directions): check them against the "
        "controller before running",
        robot, controllerName(program.format), format));
  }
  lines.push_back(
      "first a joint move to the plan's start (home), then one block per stage as planned");
  if (all_fine) {
    lines.push_back("every move ends at a fine point (an exact stop): the plan has no zones");
  } else {
    lines.push_back(
        "a move the plan blends into the next ends with its zone radius (the controller rounds "
        "the corner inside it); every other move ends at a fine point (an exact stop)");
  }
  return lines;
}

}  // namespace

ControllerProgram buildControllerProgram(const Plan& plan, ExportFormat format) {
  ControllerProgram program;
  program.plan = &plan;
  program.format = format;
  program.io = plan.task.io;
  const RobotModel& robot = plan.task.robot;
  const auto& conventions = robot.spec().controllers;
  if (const auto it = conventions.find(std::string(exportFormatName(format)));
      it != conventions.end()) {
    program.convention_known = true;
    program.convention = it->second;
  }
  const ControllerConvention& convention = program.convention;
  program.joint_names = convention.joint_names;
  if (program.joint_names.empty()) {
    for (int i = 0; i < kDof; ++i) program.joint_names.push_back(robot.joint(i).name);
  }
  program.X_ET = convention.X_FE.inverse() * robot.toolFrame();
  // The TCP in the world -> in the controller's base: X_CT = X_BC^-1 X_WB^-1 X_WT.
  const Pose X_CW = convention.X_BC.inverse() * robot.baseFrame().inverse();

  const PlanSamples samples(plan);
  program.instructions.push_back(startMove(samples, convention, X_CW));
  bool all_fine = true;
  for (std::size_t i = 0; i < plan.stages.size(); ++i) {
    const Stage& stage = plan.stages[i];
    const Step& step = plan.steps[i];
    const bool moves = stage.kind == StageKind::Ptp || stage.kind == StageKind::Lin;
    if (moves && !(stage.duration() > 0)) continue;  // already there: nothing to do
    Instruction ins;
    ins.stage = static_cast<int>(i);
    ins.duration = stage.duration();
    // As `plan` prints it: "grip cube" for a grip stage named "grip".
    const bool named = stage.object.empty() || stage.name.find(stage.object) != std::string::npos;
    ins.comment = fmt::format("stage {}: {}{} ({}, {:.3f} s), {}", i + 1, stage.name,
                              named ? "" : " " + stage.object, stageKindName(stage.kind),
                              stage.duration(), stage.context);
    // One sample per stage, evaluated on its own: no cache chunk is filled for it.
    const TrajectorySample end = samples.evaluate(static_cast<std::size_t>(stage.last_sample));
    const JointVector target = stageTarget(plan, stage, end);
    ins.q = convention.toController(target);
    ins.X_CT = X_CW * (stage.blend ? forwardKinematics(robot, target) : end.X_WT);
    switch (stage.kind) {
      case StageKind::Ptp: {
        ins.kind = InstructionKind::Ptp;
        ins.joint_speed_fraction = step.joint.speed;
        if (const auto* move = moveOf<JointMove>(plan, stage)) {
          setLeadingJoint(*move, ins);
        } else {
          setLeadingJointFromSamples(samples, stage, ins);
        }
        break;
      }
      case StageKind::Lin: {
        ins.kind = InstructionKind::Lin;
        ins.tcp_speed = step.linear.speed;
        ins.tcp_acceleration = step.linear.acceleration;
        ins.rotation_speed = step.linear.rotation_speed;
        // The planner leaves the rotation acceleration at the line planner's default.
        ins.rotation_acceleration = CartesianLimits{}.rotation_acceleration;
        const auto* line = moveOf<CartesianMove>(plan, stage);
        ins.slowed = line != nullptr && line->timeScaled();
        break;
      }
      case StageKind::Grip:
        ins.kind = InstructionKind::GripperClose;
        break;
      case StageKind::Release:
        ins.kind = InstructionKind::GripperOpen;
        break;
      case StageKind::Wait:
        ins.kind = InstructionKind::Wait;
        break;
    }
    if (ins.kind == InstructionKind::Ptp || ins.kind == InstructionKind::Lin) {
      ins.zone_radius = zoneRadius(plan, i);
      all_fine = all_fine && ins.zone_radius == 0;
    }
    program.instructions.push_back(std::move(ins));
  }
  program.header = headerLines(program, all_fine);
  if (!program.convention_known) {
    program.notes.push_back(fmt::format(
        "robot {} has no known {} joint convention: the program is in the model's own "
        "convention (its header says so); check the joint zeros and signs before running it",
        robot.name(), exportFormatName(format)));
  }
  return program;
}

double pauseAfter(const Instruction& ins) {
  const bool pauses = ins.kind == InstructionKind::GripperClose ||
                      ins.kind == InstructionKind::GripperOpen || ins.kind == InstructionKind::Wait;
  return pauses ? ins.duration : 0.0;
}

Result<GripperOutputs> gripperOutputs(const IoSettings& io, int first, int last,
                                      std::string_view what) {
  GripperOutputs out{io.gripper_close.value_or(first), io.gripper_open};
  const auto check = [&](int n, const char* field) -> Result<void> {
    if (n < first || n > last) {
      return fail(
          fmt::format("io.{}: {} takes outputs {} to {}, got {}", field, what, first, last, n));
    }
    return {};
  };
  PICKPLACE_CHECK(check(out.close, "gripper_close"));
  if (out.open) PICKPLACE_CHECK(check(*out.open, "gripper_open"));
  return out;
}

std::string commentBlock(const std::vector<std::string>& lines, std::string_view prefix) {
  constexpr std::size_t kWidth = 100;
  const std::size_t room = kWidth > prefix.size() + 40 ? kWidth - prefix.size() : 40;
  std::string out;
  for (const std::string& line : lines) {
    std::string_view rest = line;
    std::string_view indent;
    while (!rest.empty()) {
      std::size_t take = rest.size();
      if (indent.size() + rest.size() > room) {
        const std::size_t space = rest.rfind(' ', room - indent.size());
        take = space == std::string_view::npos || space == 0 ? rest.find(' ') : space;
        if (take == std::string_view::npos) take = rest.size();
      }
      out += fmt::format("{}{}{}\n", prefix, indent, rest.substr(0, take));
      rest.remove_prefix(take);
      while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
      indent = "  ";
    }
  }
  return out;
}

std::string gripperLine(const GripperOutputs& io, const std::function<std::string(int)>& name) {
  return fmt::format("gripper: {} on closes it, {}", name(io.close),
                     io.open ? fmt::format("{} on opens it", name(*io.open)) : "off opens it");
}

ExportedProgram exported(const ControllerProgram& program, std::vector<ExportedFile> files) {
  ExportedProgram out;
  out.files = std::move(files);
  out.convention_known = program.convention_known;
  out.notes = program.notes;
  return out;
}

std::vector<OutputSwitch> outputSwitches(const Instruction& ins, const GripperOutputs& io) {
  std::vector<OutputSwitch> out;
  if (ins.kind == InstructionKind::GripperClose) {
    if (io.open) out.push_back({*io.open, false});
    out.push_back({io.close, true});
  } else if (ins.kind == InstructionKind::GripperOpen) {
    out.push_back({io.close, false});
    if (io.open) out.push_back({*io.open, true});
  }
  return out;
}

std::string sanitizedName(std::string_view name, std::size_t max_length, std::string_view prefix) {
  std::string out;
  for (const char c : name) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9');
    out += ok ? c : '_';
  }
  const bool letter_first =
      !out.empty() && ((out[0] >= 'A' && out[0] <= 'Z') || (out[0] >= 'a' && out[0] <= 'z'));
  if (!letter_first) out = std::string(prefix) + out;
  if (out.size() > max_length) out.resize(max_length);
  return out;
}

bool isIdentifier(std::string_view name, std::size_t max_length) {
  if (name.empty() || name.size() > max_length) return false;
  if (name[0] >= '0' && name[0] <= '9') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

std::string fixed(double value, int decimals) {
  std::string text = fmt::format("{:.{}f}", value, decimals);
  if (text.find('.') != std::string::npos) {
    while (text.back() == '0') text.pop_back();
    if (text.back() == '.') text.pop_back();
  }
  if (text == "-0") text = "0";
  return text;
}

Vector3 rotationVector(const Rotation& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

}  // namespace pickplace::exporting
