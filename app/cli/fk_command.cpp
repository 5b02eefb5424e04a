// pickplace fk: the TCP pose for joint values, one at a time or a batch from stdin.
#include <fmt/format.h>

#include <iostream>

#include "cli/batch_lines.hpp"
#include "cli/cli_util.hpp"
#include "cli/commands.hpp"
#include "cli/kinematics_answers.hpp"
#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"

namespace pickplace::cli {
namespace {

struct FkOptions {
  std::string robot;
  bool deg = false;
  bool mm = false;
  bool json = false;
  bool batch = false;
  bool frames = false;
  std::vector<std::string> q;
};

int runBatch(const RobotModel& model, const FkOptions& options) {
  const FkBatchOptions batch{.deg = options.deg, .mm = options.mm, .frames = options.frames};
  std::string line;
  int line_number = 0;
  bool any_error = false;
  while (std::getline(std::cin, line)) {
    const BatchAnswer answer = fkBatchLine(model, line, ++line_number, batch);
    any_error = any_error || answer.bad_input;
    if (!answer.json.empty()) std::cout << answer.json << "\n";
  }
  return any_error ? kExitBadInput : 0;
}

}  // namespace

void addFkCommand(CLI::App& app) {
  auto* fk =
      app.add_subcommand("fk", "forward kinematics: the TCP pose in the world for joint values");
  auto options = std::make_shared<FkOptions>();
  addRobotOption(*fk, options->robot);
  fk->add_flag("--deg", options->deg, "joint values in degrees (default radians)");
  fk->add_flag("--mm", options->mm,
               "lengths of --json/--batch in mm (default m; the text is always in mm)");
  fk->add_flag("--json", options->json,
               "JSON: matrix (4x4 row-major, m), position [m], rpy [rad], quaternion (w,x,y,z), "
               "within_limits, warnings");
  fk->add_flag("--frames", options->frames,
               "with --json/--batch: every link frame as a 4x4 matrix");
  fk->add_flag("--batch", options->batch,
               "read one joint vector per line from stdin, print one JSON object per line");
  fk->add_option("Q", options->q, "six joint values (rad, or deg with --deg)");
  fk->callback([options] {
    const RobotModel model = loadRobotOrDie(options->robot);
    if (options->batch) {
      const int code = runBatch(model, *options);
      std::cout.flush();
      if (code != 0) std::exit(code);
      return;
    }
    std::string joined;
    for (const auto& part : options->q) joined += part + " ";
    const JointVector q =
        orDie(parseJointVector(joined, options->deg ? kDegToRad : 1.0, "joint values"));
    // A pose the arm cannot take is still computed, with a word on stderr (traj refuses it).
    for (const std::string& w : jointLimitWarnings(model, q)) {
      std::cerr << "pickplace: warning: " << w << "\n";
    }
    if (options->json) {
      std::cout << dumpJson(fkJson(model, q, options->frames, options->mm ? 1e3 : 1.0), 2) << "\n";
      return;
    }
    const JointVector q_deg = q * kRadToDeg;
    std::cout << fmt::format("robot {}, q [deg] = {:.4f}\n", quoteInput(model.name()),
                             fmt::join(q_deg.data(), q_deg.data() + kDof, ", "));
    std::cout << "TCP pose in the world:\n" << formatPose(forwardKinematics(model, q));
    std::cout << fmt::format("manipulability: {:.6g} m^3\n", manipulability(model, q));
  });
}

}  // namespace pickplace::cli
