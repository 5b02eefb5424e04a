#pragma once
// JSON forms shared by the CLI, the studio and the planner's reports. SI units; doubles are
// written in their shortest round-trip form by nlohmann-json.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pickplace/core/error.hpp"
#include "pickplace/core/types.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace {

/// 4x4 row-major, metres.
nlohmann::json matrixJson(const Pose& X);
nlohmann::json vectorJson(const JointVector& v);
nlohmann::json vectorJson(const Vector3& v);
/// {"matrix", "position" [m], "rpy" [rad], "quaternion" (w, x, y, z)}.
nlohmann::json poseJson(const Pose& X);
/// The model: name, convention, units, joints (DH row and limits), base, tool, home, named
/// poses and the home TCP pose. `robot show --json` and `GET /api/robot` print it.
/// In SI: DH rows (zeros for a general chain, whose "convention" is "chain" and which
/// adds "chain": per joint origin, axis and type, the flange; and "links": each link's visual
/// and collision shapes on its chain frame, a mesh's "mesh" an index into robotMeshFiles).
nlohmann::json robotJson(const RobotModel& model);

/// The mesh files of a model found on this machine, each once, in the order of its links.
std::vector<std::string> robotMeshFiles(const RobotModel& model);

/// An error as programs read it: {"kind": "unreachable", "message": "...", "location": {...}}.
/// The location holds only the fields that are known: "file", "line", "column", "field",
/// "task", "step", "stage" (0-based indices), "stage_name", "t_s"; {} when none is.
nlohmann::json errorJson(const Error& error);
nlohmann::json errorLocationJson(const ErrorLocation& location);

}  // namespace pickplace
