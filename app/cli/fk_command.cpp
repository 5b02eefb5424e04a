// pickplace fk: the TCP pose for joint values, one at a time or a batch from stdin.
#include <fmt/format.h>

#include <iostream>

#include "cli/cli_util.hpp"
#include "cli/commands.hpp"
#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"

namespace pickplace::cli {
namespace {

struct FkOptions {
  std::string robot;
  bool deg = false;
  bool json = false;
  bool batch = false;
  bool frames = false;
  std::vector<std::string> q;
};

nlohmann::json fkJson(const RobotModel& model, const JointVector& q, bool with_frames) {
  const LinkFrames frames = linkFrames(model, q);
  const Pose& X = frames.tcp();
  const Rpy rpy = rpyFromRotation(X.linear());
  const Quaternion quat = quaternionFromRotation(X.linear());
  nlohmann::json j;
  j["matrix"] = matrixJson(X);
  j["position"] = vectorJson(Vector3(X.translation()));
  j["rpy"] = {rpy.roll, rpy.pitch, rpy.yaw};
  j["quaternion"] = {quat.w(), quat.x(), quat.y(), quat.z()};
  j["manipulability"] = manipulability(jacobian(frames));
  if (with_frames) {
    j["frames"] = nlohmann::json::array();
    for (const Pose& F : frames.X_W) j["frames"].push_back(matrixJson(F));
  }
  return j;
}

int runBatch(const RobotModel& model, const FkOptions& options) {
  const double scale = options.deg ? kDegToRad : 1.0;
  std::string line;
  int line_number = 0;
  bool any_error = false;
  while (std::getline(std::cin, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    auto q = parseJointVector(line, scale, fmt::format("line {}", line_number));
    if (!q) {
      any_error = true;
      std::cout << nlohmann::json{{"error", q.error().message}, {"line", line_number}}.dump()
                << "\n";
      continue;
    }
    std::cout << fkJson(model, *q, options.frames).dump() << "\n";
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
  fk->add_flag("--json", options->json,
               "JSON: matrix (4x4 row-major, m), position [m], rpy [rad], quaternion (w,x,y,z)");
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
    if (options->json) {
      std::cout << fkJson(model, q, options->frames).dump(2) << "\n";
      return;
    }
    const JointVector q_deg = q * kRadToDeg;
    std::cout << fmt::format("robot {}, q [deg] = {:.4f}\n", model.name(),
                             fmt::join(q_deg.data(), q_deg.data() + kDof, ", "));
    std::cout << "TCP pose in the world:\n" << formatPose(forwardKinematics(model, q));
    std::cout << fmt::format("manipulability: {:.6g}\n", manipulability(model, q));
  });
}

}  // namespace pickplace::cli
