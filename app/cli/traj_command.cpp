// pickplace traj ptp|lin: plan one joint-space or straight-line move, print a summary, or write
// its samples as CSV/JSON.
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <memory>

#include "cli/cli_util.hpp"
#include "cli/commands.hpp"
#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/formats/atomic_file.hpp"
#include "pickplace/formats/plan_json.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/kinematics/ik.hpp"
#include "pickplace/motion/cartesian_move.hpp"
#include "pickplace/motion/joint_move.hpp"
#include "pickplace/motion/trajectory.hpp"
#include "pickplace/program/planner.hpp"

namespace pickplace::cli {
namespace {

/// One finite number from a flag, or an error naming the flag.
double parseScalarOrDie(const std::string& text, const std::string& flag) {
  auto values = parseNumberList(text, 1, flag);
  if (!values) die(values.error().message);
  return (*values)[0];
}

struct Output {
  std::string dt = "0.01";
  std::string csv, json;
};

void addOutputOptions(CLI::App& command, Output& out) {
  command.add_option("--dt", out.dt,
                     fmt::format("sampling period of --csv/--json output [s], in [{:g}, {:g}] "
                                 "(default 0.01)",
                                 kMinSampleTime, kMaxSampleTime));
  command.add_option("--csv", out.csv,
                     "write samples as CSV to FILE or - (stdout), the layout of plan --csv: "
                     "t,q1..q6,qd1..qd6,qdd1..qdd6,tcp_x,tcp_y,tcp_z,tcp_qw,tcp_qx,tcp_qy,tcp_qz,"
                     "gripper,stage; SI units (s, rad, m)");
  command.add_option("--json", out.json, "write samples as JSON to FILE or - (SI units)");
}

/// The outputs can be written and --dt is in range: checked before any planning, so a command
/// that fails leaves every file as it was.
void checkOutputsAndDtOrDie(const Output& out) {
  if (out.csv.empty() && out.json.empty()) return;
  const double dt = parseScalarOrDie(out.dt, "--dt");
  if (!(dt >= kMinSampleTime && dt <= kMaxSampleTime)) {
    die(fmt::format("--dt: the sampling period must lie in [{:g}, {:g}] s, got {:g} s",
                    kMinSampleTime, kMaxSampleTime, dt));
  }
  if (out.csv == "-" && out.json == "-") die("--csv and --json cannot both write to stdout");
  cli::checkOutputsOrDie({&out.csv, &out.json});
}

/// Samples the trajectory and writes what was asked for (every file renamed into place only
/// when all are built); false when nothing was asked.
bool writeSamples(const RobotModel& model, const Trajectory& trajectory, const Output& out) {
  if (out.csv.empty() && out.json.empty()) return false;
  const double dt = parseScalarOrDie(out.dt, "--dt");
  if (trajectory.duration() / dt > kMaxTrajectorySamples) {
    die(fmt::format("--dt: {:.6g} s sampled every {:g} s would take {:.0f} samples, more than "
                    "the cap of {:.0f}",
                    trajectory.duration(), dt, trajectory.duration() / dt, kMaxTrajectorySamples),
        kExitFailure);
  }
  const auto samples = orDie(sampleTrajectory(model, trajectory, dt));
  std::vector<std::pair<std::string, std::string>> files;
  std::string for_stdout;
  const auto add = [&](const std::string& path, std::string contents) {
    if (path == "-") {
      for_stdout = std::move(contents);
    } else if (!path.empty()) {
      files.emplace_back(path, std::move(contents));
    }
  };
  if (!out.csv.empty()) {
    std::vector<int> stage;
    stage.reserve(samples.size());
    for (const TrajectorySample& s : samples) stage.push_back(s.segment);
    add(out.csv, orDie(trajectoryCsv(samples, std::vector<double>(samples.size(), 0.0), stage)));
  }
  if (!out.json.empty()) add(out.json, samplesToJson(trajectory, samples, dt) + "\n");
  if (!files.empty()) orDie(writeFilesAtomically(files));
  if (!for_stdout.empty()) writeOutput("-", for_stdout);
  return true;
}

void printWarnings(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) std::cerr << "pickplace: warning: " << w << "\n";
}

// --- ptp -----------------------------------------------------------------------------------

struct PtpOptions {
  std::string robot, from, to, profile, duration, blend, from_velocity, to_velocity,
      from_acceleration, to_acceleration, sync = "phase", speed = "1";
  bool deg = false;
  Output out;
};

void runPtp(const PtpOptions& o) {
  checkOutputsAndDtOrDie(o.out);
  const RobotModel model = loadRobotOrDie(o.robot);
  const double scale = o.deg ? kDegToRad : 1.0;
  JointMoveRequest r;
  r.from = orDie(parseJointVector(o.from, scale, "--from"));
  r.to = orDie(parseJointVector(o.to, scale, "--to"));
  r.profile = orDie(parseProfileType(o.profile));
  r.speed = parseScalarOrDie(o.speed, "--speed");
  if (!o.duration.empty()) r.duration = parseScalarOrDie(o.duration, "--duration");
  if (!o.blend.empty()) r.blend = parseScalarOrDie(o.blend, "--blend");
  if (!o.from_velocity.empty())
    r.from_velocity = orDie(parseJointVector(o.from_velocity, scale, "--from-velocity"));
  if (!o.to_velocity.empty())
    r.to_velocity = orDie(parseJointVector(o.to_velocity, scale, "--to-velocity"));
  if (!o.from_acceleration.empty())
    r.from_acceleration =
        orDie(parseJointVector(o.from_acceleration, scale, "--from-acceleration"));
  if (!o.to_acceleration.empty())
    r.to_acceleration = orDie(parseJointVector(o.to_acceleration, scale, "--to-acceleration"));
  r.synchronization = orDie(parsePtpSynchronization(o.sync));
  const JointMove move = orDie(planJointMove(model, r));
  std::vector<std::string> warnings;
  for (const LimitWarning& w : move.warnings) warnings.push_back(w.message);
  printWarnings(warnings);

  Trajectory trajectory;
  orDie(trajectory.append(move, "ptp"));
  if (writeSamples(model, trajectory, o.out)) return;

  std::cout << fmt::format("ptp {} on {}: duration {:.6f} s", profileTypeName(move.profile),
                           model.name(), move.duration);
  if (move.leading_joint >= 0)
    std::cout << fmt::format(" (minimum time, set by joint {} ({}), speed {})",
                             move.leading_joint + 1, model.joint(move.leading_joint).name, r.speed);
  else if (r.duration)
    std::cout << " (as given)";
  std::cout << "\n";
  std::cout << "joint   from [deg]    to [deg]   peak vel [deg/s] (limit)   peak acc [deg/s^2] "
               "(limit)\n";
  for (int i = 0; i < kDof; ++i) {
    const ProfilePeaks p = move.joints[static_cast<size_t>(i)].peaks();
    const JointLimits& l = model.limits(i);
    std::cout << fmt::format("{:>5} {:12.4f} {:11.4f} {:12.4f} ({:8.2f}) {:14.4f} ({:9.2f})\n",
                             i + 1, r.from[i] * kRadToDeg, r.to[i] * kRadToDeg,
                             p.velocity * kRadToDeg, l.max_velocity * kRadToDeg,
                             p.acceleration * kRadToDeg, l.max_acceleration * kRadToDeg);
  }
}

// --- lin -----------------------------------------------------------------------------------

struct LinOptions {
  std::string robot, from_pose, to_pose, speed, acceleration, rotation_speed, profile = "lspb",
                                                                              near;
  bool mm = false, deg = false;
  Output out;
};

Pose parsePoseOrDie(const std::string& text, const std::string& flag, bool mm, bool deg) {
  const auto v = orDie(parseNumberList(text, 6, flag));
  const double ls = mm ? kMmToM : 1.0, as = deg ? kDegToRad : 1.0;
  for (int i = 0; i < 3; ++i) {
    if (!(std::abs(v[static_cast<size_t>(i)] * ls) <= kMaxPoseDistance)) {
      die(fmt::format("{}: a position coordinate beyond {:g} m", flag, kMaxPoseDistance));
    }
  }
  return poseFromXyzRpy(Vector3(v[0] * ls, v[1] * ls, v[2] * ls),
                        Rpy{v[3] * as, v[4] * as, v[5] * as});
}

/// A TCP limit from its flag in the command's units (scale to SI), > 0.
void readLimitOrDie(const std::string& text, const char* flag, double scale, const char* unit,
                    double& limit) {
  if (text.empty()) return;
  const double value = parseScalarOrDie(text, flag);
  if (!(value > 0)) die(fmt::format("{} must be > 0 {}, got {}", flag, unit, quoteInput(text)));
  limit = value * scale;
}

void runLin(const LinOptions& o) {
  checkOutputsAndDtOrDie(o.out);
  const RobotModel model = loadRobotOrDie(o.robot);
  const IkSolver ik(model);
  CartesianMoveRequest r;
  r.from = parsePoseOrDie(o.from_pose, "--from-pose", o.mm, o.deg);
  r.to = parsePoseOrDie(o.to_pose, "--to-pose", o.mm, o.deg);
  r.profile = orDie(parseProfileType(o.profile));
  if (r.profile != ProfileType::Lspb && r.profile != ProfileType::SCurve)
    die(fmt::format("--profile: a line takes lspb or scurve, not {}", quoteInput(o.profile)));
  // With --mm and --deg every length and angle flag is in those units, rates included.
  const double ls = o.mm ? kMmToM : 1.0, as = o.deg ? kDegToRad : 1.0;
  const char* length_unit = o.mm ? "mm" : "m";
  const char* angle_unit = o.deg ? "deg" : "rad";
  readLimitOrDie(o.speed, "--speed", ls, o.mm ? "mm/s" : "m/s", r.limits.speed);
  readLimitOrDie(o.acceleration, "--acceleration", ls, o.mm ? "mm/s^2" : "m/s^2",
                 r.limits.acceleration);
  readLimitOrDie(o.rotation_speed, "--rotation-speed", as, o.deg ? "deg/s" : "rad/s",
                 r.limits.rotation_speed);
  // The line's duration is at least its length over the speed: refuse a crawl before the IK
  // samples would fill the memory (the planner's own cap says the same).
  const double length = (r.to.translation() - r.from.translation()).norm();
  if (length / r.limits.speed > kMaxLinKnots * 1e-3) {
    die(fmt::format("--speed: {:g} {}/s over {:.3f} {} would take {:.6g} s, more than the {:g} s "
                    "a line may take",
                    r.limits.speed / ls, length_unit, length / ls, length_unit,
                    length / r.limits.speed, kMaxLinKnots * 1e-3),
        kExitFailure);
  }
  const JointVector near =
      o.near.empty() ? model.home() : orDie(parseJointVector(o.near, as, "--near"));
  auto start = ik.solveNearest(r.from, near);
  if (!start) {
    die("the start pose has no IK solution: " + start.error().message,
        exitCodeOf(start.error().kind));
  }
  r.start = start->q;
  const CartesianMove move = orDie(planCartesianMove(model, ik, r));
  printWarnings(move.warnings());

  Trajectory trajectory;
  orDie(trajectory.append(move, "lin"));
  if (writeSamples(model, trajectory, o.out)) return;

  std::cout << fmt::format("lin {} on {}: {:.3f} mm, {:.3f} deg rotation, duration {:.6f} s{}\n",
                           profileTypeName(r.profile), quoteInput(model.name()),
                           move.length() * 1e3, move.rotationAngle() * kRadToDeg, move.duration(),
                           move.timeScaled() ? " (slowed down for the joint limits)" : "");
  std::cout << fmt::format(
      "TCP limits: {:g} {}/s, {:g} {}/s^2, {:g} {}/s; branch {}; {} IK solutions\n",
      r.limits.speed / ls, length_unit, r.limits.acceleration / ls, length_unit,
      r.limits.rotation_speed / as, angle_unit,
      !ik.isAnalytic() ? "numeric"
      : move.endBranch() == move.branch()
          ? branchLabel(move.branch())
          : branchLabel(move.branch()) + " to " + branchLabel(move.endBranch()),
      move.ikSolves());
  const JointVector q0 = move.start() * kRadToDeg, q1 = move.end() * kRadToDeg;
  std::cout << fmt::format("start q [deg]: {:.4f}\n", fmt::join(q0.data(), q0.data() + kDof, ", "));
  std::cout << fmt::format("end   q [deg]: {:.4f}\n", fmt::join(q1.data(), q1.data() + kDof, ", "));
}

}  // namespace

void addTrajCommand(CLI::App& app) {
  auto* traj = app.add_subcommand("traj", "plan one move (ptp or lin) and print or sample it");
  traj->require_subcommand(1);

  auto* ptp =
      traj->add_subcommand("ptp", "synchronised joint move: all joints start and end together");
  auto po = std::make_shared<PtpOptions>();
  addRobotOption(*ptp, po->robot);
  ptp->add_option("--from", po->from, "start joints: six numbers [rad, or deg with --deg]")
      ->required();
  ptp->add_option("--to", po->to, "goal joints: six numbers [rad, or deg with --deg]")->required();
  ptp->add_option("--profile", po->profile, "cubic | quintic | lspb | scurve")->required();
  ptp->add_option("--duration", po->duration,
                  "move duration [s], honoured as given (warns when a joint exceeds a limit); "
                  "default: the minimum time under the robot's limits");
  ptp->add_option("--blend", po->blend,
                  "lspb blend time [s] (default 0.2 of --duration, or minimum time)");
  ptp->add_option("--from-velocity", po->from_velocity,
                  "start joint velocities: six numbers [rad/s, or deg/s with --deg] (cubic, "
                  "quintic, scurve)");
  ptp->add_option("--to-velocity", po->to_velocity,
                  "goal joint velocities: six numbers [rad/s, or deg/s with --deg] (cubic, "
                  "quintic, scurve)");
  ptp->add_option("--from-acceleration", po->from_acceleration,
                  "start joint accelerations: six numbers [rad/s^2, or deg/s^2 with --deg] "
                  "(quintic, scurve)");
  ptp->add_option("--to-acceleration", po->to_acceleration,
                  "goal joint accelerations: six numbers [rad/s^2, or deg/s^2 with --deg] "
                  "(quintic, scurve)");
  ptp->add_option("--sync", po->sync,
                  "phase (default: every joint on the straight line in joint space) | time "
                  "(every joint its own lspb/scurve shape, stretched to the common duration)");
  ptp->add_option("--speed", po->speed,
                  "fraction (0, 1] of the joint limits (velocity x s, acceleration x s^2, jerk "
                  "x s^3); default 1");
  ptp->add_flag("--deg", po->deg,
                "joint values in deg, deg/s and deg/s^2 (default rad, rad/s, rad/s^2)");
  addOutputOptions(*ptp, po->out);
  ptp->callback([po] { runPtp(*po); });

  auto* lin = traj->add_subcommand(
      "lin", "straight-line TCP move (SLERP orientation), IK at every 1 ms of the line");
  auto lo = std::make_shared<LinOptions>();
  addRobotOption(*lin, lo->robot);
  lin->add_option("--from-pose", lo->from_pose,
                  "start TCP pose x,y,z,roll,pitch,yaw [m and rad; --mm, --deg]")
      ->required();
  lin->add_option("--to-pose", lo->to_pose,
                  "goal TCP pose x,y,z,roll,pitch,yaw [m and rad; --mm, --deg]")
      ->required();
  lin->add_option("--speed", lo->speed, "TCP speed limit [m/s, mm/s with --mm] (default 0.25 m/s)");
  lin->add_option("--acceleration", lo->acceleration,
                  "TCP acceleration limit [m/s^2, mm/s^2 with --mm] (default 1 m/s^2)");
  lin->add_option("--rotation-speed", lo->rotation_speed,
                  "TCP rotation speed limit [rad/s, deg/s with --deg] (default 1.5 rad/s)");
  lin->add_option("--profile", lo->profile, "path profile: lspb | scurve (default lspb)");
  lin->add_option("--near", lo->near,
                  "start from the IK solution nearest to these joints [rad, or deg with --deg] "
                  "(default: the robot's home)");
  lin->add_flag("--mm", lo->mm, "pose positions, --speed and --acceleration in mm (default m)");
  lin->add_flag("--deg", lo->deg, "pose angles, --rotation-speed and --near in deg (default rad)");
  addOutputOptions(*lin, lo->out);
  lin->callback([lo] { runLin(*lo); });
}

}  // namespace pickplace::cli
