// pickplace ik: every inverse-kinematics solution of a TCP pose, one pose at a time or a batch
// from stdin. Contract (docs/inverse-kinematics.md):
//   pickplace ik [--robot R] [--all] [--near Q1,...,Q6] [--branch B] [--json] [--mm] [--deg]
//                (--matrix "16 numbers" | --pose x,y,z,roll,pitch,yaw | --batch)
// Exit codes: 0 solved, 1 no solution (out of reach, outside the limits), 2 bad input.
#include <fmt/format.h>

#include <iostream>
#include <optional>

#include "cli/batch_lines.hpp"
#include "cli/cli_util.hpp"
#include "cli/commands.hpp"
#include "cli/kinematics_answers.hpp"
#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/kinematics/ik.hpp"

namespace pickplace::cli {
namespace {

struct IkOptionsCli {
  std::string robot;
  std::string matrix;
  std::string pose;
  std::string near;
  std::string branch;
  bool all = false;
  bool json = false;
  bool batch = false;
  bool mm = false;
  bool deg = false;
};

double lengthScale(const IkOptionsCli& o) {
  return o.mm ? kMmToM : 1.0;
}
double angleScale(const IkOptionsCli& o) {
  return o.deg ? kDegToRad : 1.0;
}

Result<Pose> parsePose(const std::string& text, double length_scale, double angle_scale) {
  auto values = parseNumberList(text, 6, "--pose x,y,z,roll,pitch,yaw");
  if (!values) return tl::unexpected(values.error());
  const auto& v = *values;
  return poseFromXyzRpy(Vector3(v[0], v[1], v[2]) * length_scale,
                        {v[3] * angle_scale, v[4] * angle_scale, v[5] * angle_scale});
}

std::string label(const IkSolution& s) {
  return s.has_branch ? branchLabel(s.branch) : "numeric";
}

std::string solvedText(const IkSolver& solver, const Pose& X, const Solved& s, bool all, bool deg) {
  std::string out = fmt::format(
      "robot {} ({} solver: {}), TCP pose in the world:\n", quoteInput(solver.model().name()),
      s.result.diagnostics.analytic ? "analytic" : "numeric", solver.solverClass());
  out += formatPose(X);
  size_t inside = 0;
  for (const IkSolution& sol : s.result) inside += sol.within_limits ? 1 : 0;
  out += fmt::format("{}", s.result.describe());
  if (!all && inside < s.result.solutions.size())
    out += " (--all lists those outside the limits too)";
  out += "\n";
  if (s.result.empty()) return out;
  const double k = deg ? kRadToDeg : 1.0;
  // Each joint column is 10 wide with a space before it, so -180.0000 never touches its
  // neighbour; the singularity distances: wrist and elbow |sin| of an angle [-], shoulder in mm.
  out += fmt::format("     {:<17} ", "branch");
  for (int i = 1; i <= kDof; ++i)
    out += fmt::format(" {:>10}", fmt::format("q{} [{}]", i, deg ? "deg" : "rad"));
  out += fmt::format("  {:<7} {:>12} {:>14} {:>12}\n", "limits", "wrist |sin|", "shoulder [mm]",
                     "elbow |sin|");
  int n = 0;
  for (const IkSolution& sol : s.result) {
    if (!all && !sol.within_limits) continue;
    ++n;
    std::string qs;
    for (int i = 0; i < kDof; ++i) qs += fmt::format(" {:10.4f}", sol.q[i] * k);
    std::string sing = sol.has_branch
                           ? fmt::format("{:12.3g} {:14.4g} {:12.3g}", sol.singularity.wrist,
                                         sol.singularity.shoulder * 1e3, sol.singularity.elbow)
                           : "";
    out += fmt::format("{} {:>2} {:<17} {}  {:<7} {}\n", &sol == s.chosen ? "*" : " ", n,
                       label(sol), qs, sol.within_limits ? "ok" : "OUTSIDE", sing);
  }
  if (s.chosen) {
    out += "* chosen: the solution within the limits nearest to the reference\n";
  } else {
    out += fmt::format("no solution chosen: {}\n", s.choice_error);
  }
  if (!s.result.diagnostics.analytic) {
    out += fmt::format("numeric solver: {} iterations, {} restarts\n",
                       s.result.diagnostics.iterations, s.result.diagnostics.restarts);
  }
  return out;
}

int runBatch(const IkSolver& solver, const IkOptionsCli& o, const JointVector& reference,
             const std::optional<Branch>& branch) {
  const IkBatchOptions batch{.mm = o.mm, .all = o.all, .reference = reference, .branch = branch};
  std::string line;
  int line_number = 0;
  bool bad_input = false, unsolved = false;
  while (std::getline(std::cin, line)) {
    const BatchAnswer answer = ikBatchLine(solver, line, ++line_number, batch);
    bad_input = bad_input || answer.bad_input;
    unsolved = unsolved || answer.unsolved;
    if (!answer.json.empty()) std::cout << answer.json << "\n";
  }
  std::cout.flush();
  return bad_input ? kExitBadInput : (unsolved ? kExitFailure : 0);
}

}  // namespace

void addIkCommand(CLI::App& app) {
  auto* ik = app.add_subcommand(
      "ik", "inverse kinematics: every joint solution for a TCP pose in the world");
  auto o = std::make_shared<IkOptionsCli>();
  addRobotOption(*ik, o->robot);
  auto* matrix = ik->add_option("--matrix", o->matrix,
                                "4x4 TCP pose, 16 numbers row-major, translation in m (mm with "
                                "--mm)");
  auto* pose = ik->add_option("--pose", o->pose,
                              "x,y,z,roll,pitch,yaw: position in m (mm with --mm), fixed-axis "
                              "roll-pitch-yaw R = Rz Ry Rx in rad (deg with --deg)");
  auto* batch = ik->add_flag("--batch", o->batch,
                             "read one pose per line from stdin (16 numbers, as --matrix), "
                             "print one JSON object per line");
  matrix->excludes(pose);
  batch->excludes(matrix);
  batch->excludes(pose);
  ik->add_option("--near", o->near,
                 "reference joint values Q1,...,Q6 in rad (deg with --deg): the chosen solution "
                 "is the one within the limits nearest to it (default: the home pose)");
  ik->add_option("--branch", o->branch,
                 "choose this branch instead of the nearest: front|back/up|down/noflip|flip");
  ik->add_flag("--all", o->all, "list the solutions outside the joint limits too");
  ik->add_flag("--json", o->json,
               "JSON: {\"solutions\": [{\"q\" [rad], \"branch\", \"within_limits\", "
               "\"singularity\"}], \"chosen\", ...}");
  ik->add_flag("--mm", o->mm, "positions in millimetres (default metres)");
  ik->add_flag("--deg", o->deg, "angles in degrees (default radians), also in the table");
  ik->callback([o] {
    const RobotModel model = loadRobotOrDie(o->robot);
    const IkSolver solver(model);
    const JointVector reference =
        o->near.empty() ? model.home() : orDie(parseJointVector(o->near, angleScale(*o), "--near"));
    std::optional<Branch> branch;
    if (!o->branch.empty()) {
      branch = orDie(parseBranch(o->branch));
      if (!solver.isAnalytic()) {
        die(fmt::format("--branch: robot {} has no analytic solver, so no branches ({})",
                        model.name(), solver.whyNotAnalytic()));
      }
    }
    if (o->batch) {
      const int code = runBatch(solver, *o, reference, branch);
      if (code != 0) std::exit(code);
      return;
    }
    if (o->matrix.empty() && o->pose.empty()) {
      die("give the TCP pose with --matrix \"16 numbers\" or --pose x,y,z,roll,pitch,yaw (or "
          "--batch)");
    }
    const Pose X = o->matrix.empty() ? orDie(parsePose(o->pose, lengthScale(*o), angleScale(*o)))
                                     : orDie(parseMatrix(o->matrix, lengthScale(*o), "--matrix"));
    const Solved s = solve(solver, X, reference, branch);
    if (s.result.diagnostics.failure == IkFailure::InvalidPose)
      die(s.result.describe(), kExitBadInput);
    if (o->json) {
      std::cout << dumpJson(solvedJson(solver, s, o->all), 2) << "\n";
    } else {
      std::cout << solvedText(solver, X, s, o->all, o->deg);
    }
    std::cout.flush();
    if (!s.chosen) die(s.choice_error, kExitFailure);
  });
}

}  // namespace pickplace::cli
