// pickplace ik: every inverse-kinematics solution of a TCP pose, one pose at a time or a batch
// from stdin. Contract (docs/inverse-kinematics.md):
//   pickplace ik [--robot R] [--all] [--near Q1,...,Q6] [--branch B] [--json] [--mm] [--deg]
//                (--matrix "16 numbers" | --pose x,y,z,roll,pitch,yaw | --batch)
// Exit codes: 0 solved, 1 no solution (out of reach, outside the limits), 2 bad input.
#include <fmt/format.h>

#include <iostream>
#include <optional>

#include "cli/cli_util.hpp"
#include "cli/commands.hpp"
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

/// 16 numbers, row-major, translation in m (mm with --mm); the last row must be 0 0 0 1.
Result<Pose> parseMatrix(const std::string& text, double length_scale, const std::string& what) {
  auto values = parseNumberList(text, 16, what);
  if (!values) return tl::unexpected(values.error());
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) M(r, c) = (*values)[static_cast<size_t>(4 * r + c)];
  }
  if (M(3, 0) != 0 || M(3, 1) != 0 || M(3, 2) != 0 || M(3, 3) != 1) {
    return fail(fmt::format("{}: the last row must be 0 0 0 1, got {} {} {} {}", what, M(3, 0),
                            M(3, 1), M(3, 2), M(3, 3)));
  }
  Pose X = Pose::Identity();
  X.linear() = M.topLeftCorner<3, 3>();
  X.translation() = M.topRightCorner<3, 1>() * length_scale;
  if (!isRotation(X.linear(), 1e-6)) {
    const Rotation& R = X.linear();
    return fail(fmt::format(
        "{}: the rotation part is not orthonormal (max |R^T R - I| = {:.3g}, det R = {:.6g}; "
        "tolerance 1e-6)",
        what, (R.transpose() * R - Rotation::Identity()).cwiseAbs().maxCoeff(), R.determinant()));
  }
  return X;
}

Result<Pose> parsePose(const std::string& text, double length_scale, double angle_scale) {
  auto values = parseNumberList(text, 6, "--pose x,y,z,roll,pitch,yaw");
  if (!values) return tl::unexpected(values.error());
  const auto& v = *values;
  return poseFromXyzRpy(Vector3(v[0], v[1], v[2]) * length_scale,
                        {v[3] * angle_scale, v[4] * angle_scale, v[5] * angle_scale});
}

struct Solved {
  IkResult result;
  const IkSolution* chosen = nullptr;
  std::string choice_error;  ///< why none was chosen
};

Solved solve(const IkSolver& solver, const Pose& X, const JointVector& reference,
             const std::optional<Branch>& branch) {
  Solved s;
  s.result = solver.solveAll(X, reference);
  if (branch) {
    double best = INFINITY;
    bool exists = false;
    for (const IkSolution& sol : s.result) {
      if (!(sol.branch == *branch) || !sol.has_branch) continue;
      exists = true;
      if (!sol.within_limits) continue;
      const double d = jointDistance(sol.q, reference);
      if (d < best) {
        best = d;
        s.chosen = &sol;
      }
    }
    if (!s.chosen) {
      s.choice_error =
          s.result.empty() ? s.result.describe()
          : exists
              ? fmt::format("the {} solution is outside the joint limits", branchLabel(*branch))
              : fmt::format("branch {} has no solution for this pose", branchLabel(*branch));
    }
  } else {
    s.chosen = nearestSolution(s.result, reference);
    if (!s.chosen) s.choice_error = s.result.describe();
  }
  return s;
}

std::string label(const IkSolution& s) {
  return s.has_branch ? branchLabel(s.branch) : "numeric";
}

nlohmann::json solvedJson(const IkSolver& solver, const Solved& s, bool all) {
  nlohmann::json j;
  j["robot"] = solver.model().name();
  j["solver"] = s.result.diagnostics.analytic ? "analytic" : "numeric";
  j["ik_class"] = solver.solverClass();  // "opw", "ur" or "numeric"
  j["solutions"] = nlohmann::json::array();
  j["chosen"] = nullptr;
  int index = 0;
  for (const IkSolution& sol : s.result) {
    if (!all && !sol.within_limits) continue;
    nlohmann::json js;
    js["q"] = vectorJson(sol.q);
    js["branch"] = label(sol);
    js["within_limits"] = sol.within_limits;
    if (sol.has_branch) {
      js["singularity"] = {{"wrist", sol.singularity.wrist},
                           {"shoulder_m", sol.singularity.shoulder},
                           {"elbow", sol.singularity.elbow}};
    }
    if (&sol == s.chosen) j["chosen"] = index;
    j["solutions"].push_back(js);
    ++index;
  }
  const IkDiagnostics& d = s.result.diagnostics;
  j["count"] = s.result.solutions.size();
  if (d.truncated) j["truncated"] = true;
  if (!d.analytic) {
    j["iterations"] = d.iterations;
    j["restarts"] = d.restarts;
    j["position_error_m"] = d.position_error;
    j["orientation_error_rad"] = d.orientation_error;
  }
  if (!s.chosen) {
    j["error"] = s.choice_error;
    if (d.failure == IkFailure::OutOfReach) j["out_of_reach_by_m"] = d.out_of_reach_by;
  }
  return j;
}

std::string solvedText(const IkSolver& solver, const Pose& X, const Solved& s, bool all, bool deg) {
  std::string out =
      fmt::format("robot {} ({} solver: {}), TCP pose in the world:\n", solver.model().name(),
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
  out += fmt::format("     {:<17} {:>52}  {:<7} {:>8} {:>12} {:>8}\n", "branch",
                     fmt::format("q1 .. q6 [{}]", deg ? "deg" : "rad"), "limits", "wrist",
                     "shoulder[mm]", "elbow");
  int n = 0;
  for (const IkSolution& sol : s.result) {
    if (!all && !sol.within_limits) continue;
    ++n;
    std::string qs;
    for (int i = 0; i < kDof; ++i) qs += fmt::format("{:9.4f}", sol.q[i] * k);
    std::string sing = sol.has_branch
                           ? fmt::format("{:8.2g} {:12.4g} {:8.2g}", sol.singularity.wrist,
                                         sol.singularity.shoulder * 1e3, sol.singularity.elbow)
                           : "";
    out += fmt::format("{} {:>2} {:<17} {:>52}  {:<7} {}\n", &sol == s.chosen ? "*" : " ", n,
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
  std::string line;
  int line_number = 0;
  bool bad_input = false, unsolved = false;
  while (std::getline(std::cin, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    auto X = parseMatrix(line, lengthScale(o), fmt::format("line {}", line_number));
    if (!X) {
      bad_input = true;
      std::cout << nlohmann::json{{"error", X.error().message}, {"line", line_number}}.dump()
                << "\n";
      continue;
    }
    const Solved s = solve(solver, *X, reference, branch);
    unsolved = unsolved || s.chosen == nullptr;
    nlohmann::json j = solvedJson(solver, s, o.all);
    j["line"] = line_number;
    std::cout << j.dump() << "\n";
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
      std::cout << solvedJson(solver, s, o->all).dump(2) << "\n";
    } else {
      std::cout << solvedText(solver, X, s, o->all, o->deg);
    }
    std::cout.flush();
    if (!s.chosen) die(s.choice_error, kExitFailure);
  });
}

}  // namespace pickplace::cli
