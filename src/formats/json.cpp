#include "pickplace/formats/json.hpp"

#include <algorithm>
#include <vector>

#include "pickplace/core/rotation.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"

namespace pickplace {

nlohmann::json matrixJson(const Pose& X) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < 4; ++c) row.push_back(X.matrix()(r, c));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json vectorJson(const JointVector& v) {
  return nlohmann::json(std::vector<double>(v.data(), v.data() + v.size()));
}

nlohmann::json vectorJson(const Vector3& v) {
  return nlohmann::json({v.x(), v.y(), v.z()});
}

nlohmann::json poseJson(const Pose& X) {
  const Rpy rpy = rpyFromRotation(X.linear());
  const Quaternion quat = quaternionFromRotation(X.linear());
  return {{"matrix", matrixJson(X)},
          {"position", vectorJson(Vector3(X.translation()))},
          {"rpy", {rpy.roll, rpy.pitch, rpy.yaw}},
          {"quaternion", {quat.w(), quat.x(), quat.y(), quat.z()}}};
}

namespace {

nlohmann::json shapeJson(const LinkShape& shape, const std::vector<std::string>& mesh_files) {
  static constexpr const char* kKinds[] = {"box", "cylinder", "sphere", "mesh"};
  nlohmann::json j{{"kind", kKinds[static_cast<int>(shape.kind)]},
                   {"origin", matrixJson(shape.origin)}};
  switch (shape.kind) {
    case LinkShape::Kind::Box:
      j["size"] = vectorJson(shape.size);
      break;
    case LinkShape::Kind::Cylinder:
      j["radius"] = shape.radius;
      j["length"] = shape.length;
      break;
    case LinkShape::Kind::Sphere:
      j["radius"] = shape.radius;
      break;
    case LinkShape::Kind::Mesh: {
      j["uri"] = shape.mesh_uri;
      j["scale"] = vectorJson(shape.scale);
      const auto it = std::find(mesh_files.begin(), mesh_files.end(), shape.mesh_path);
      j["file"] = shape.mesh_path.empty() ? nlohmann::json() : nlohmann::json(shape.mesh_path);
      j["mesh"] =
          it == mesh_files.end() ? nlohmann::json() : nlohmann::json(it - mesh_files.begin());
      break;
    }
  }
  j["rgba"] = shape.rgba;
  return j;
}

/// A general chain: per joint its origin (4x4), axis and type; the flange in joint frame 6;
/// every link's geometry on its chain frame.
void addChainJson(const RobotModel& model, nlohmann::json& j) {
  nlohmann::json chain{{"joints", nlohmann::json::array()},
                       {"flange", matrixJson(model.flangeInLastJoint())}};
  for (int i = 0; i < kDof; ++i) {
    const ChainJoint& joint = model.chainJoint(i);
    chain["joints"].push_back(
        {{"origin", matrixJson(joint.origin)},
         {"axis", vectorJson(joint.axis)},
         {"type", joint.type == JointType::Prismatic ? "prismatic" : "revolute"}});
  }
  j["chain"] = std::move(chain);
  j["root_link"] = model.spec().root_link;
  j["tip_link"] = model.spec().tip_link;
  j["source"] = model.spec().source_file;
  const std::vector<std::string> mesh_files = robotMeshFiles(model);
  j["links"] = nlohmann::json::array();
  for (const LinkGeometry& link : model.spec().links) {
    nlohmann::json entry{{"name", link.name},
                         {"frame", link.frame},
                         {"X_frame_link", matrixJson(link.X_frame_link)},
                         {"visual", nlohmann::json::array()},
                         {"collision", nlohmann::json::array()}};
    for (const LinkShape& shape : link.visual)
      entry["visual"].push_back(shapeJson(shape, mesh_files));
    for (const LinkShape& shape : link.collision) {
      entry["collision"].push_back(shapeJson(shape, mesh_files));
    }
    j["links"].push_back(std::move(entry));
  }
}

}  // namespace

std::vector<std::string> robotMeshFiles(const RobotModel& model) {
  std::vector<std::string> files;
  for (const LinkGeometry& link : model.spec().links) {
    for (const auto* shapes : {&link.visual, &link.collision}) {
      for (const LinkShape& shape : *shapes) {
        if (shape.kind != LinkShape::Kind::Mesh || shape.mesh_path.empty()) continue;
        if (std::find(files.begin(), files.end(), shape.mesh_path) == files.end()) {
          files.push_back(shape.mesh_path);
        }
      }
    }
  }
  return files;
}

nlohmann::json robotJson(const RobotModel& model) {
  nlohmann::json j;
  j["name"] = model.name();
  j["convention"] = !model.hasDh()                                 ? "chain"
                    : model.convention() == DhConvention::Modified ? "modified"
                                                                   : "standard";
  j["chain_length"] = model.chainLength();
  j["units"] = {{"length", "m"},
                {"angle", "rad"},
                {"velocity", "rad/s"},
                {"acceleration", "rad/s^2"},
                {"jerk", "rad/s^3"}};
  j["joints"] = nlohmann::json::array();
  for (int i = 0; i < kDof; ++i) {
    const JointSpec& joint = model.joint(i);
    j["joints"].push_back({{"index", i + 1},
                           {"name", joint.name},
                           {"alpha", joint.dh.alpha},
                           {"a", joint.dh.a},
                           {"d", joint.dh.d},
                           {"offset", joint.dh.theta_offset},
                           {"min", joint.limits.min},
                           {"max", joint.limits.max},
                           {"max_velocity", joint.limits.max_velocity},
                           {"max_acceleration", joint.limits.max_acceleration},
                           {"max_jerk", joint.limits.max_jerk}});
  }
  j["base"] = poseJson(model.baseFrame());
  j["tool"] = poseJson(model.toolFrame());
  j["home"] = vectorJson(model.home());
  j["poses"] = nlohmann::json::object();
  for (const auto& [name, q] : model.namedPoses()) j["poses"][name] = vectorJson(q);
  j["home_tcp"] = poseJson(forwardKinematics(model, model.home()));
  if (!model.hasDh()) addChainJson(model, j);
  return j;
}

nlohmann::json errorLocationJson(const ErrorLocation& location) {
  nlohmann::json j = nlohmann::json::object();
  if (!location.file.empty()) j["file"] = location.file;
  if (location.line > 0) j["line"] = location.line;
  if (location.column > 0) j["column"] = location.column;
  if (!location.field.empty()) j["field"] = location.field;
  if (location.task >= 0) j["task"] = location.task;
  if (location.step >= 0) j["step"] = location.step;
  if (location.stage >= 0) j["stage"] = location.stage;
  if (!location.stage_name.empty()) j["stage_name"] = location.stage_name;
  if (location.hasTime()) j["t_s"] = location.time_s;
  return j;
}

nlohmann::json errorJson(const Error& error) {
  return {{"kind", std::string(errorKindName(error.kind))},
          {"message", error.message},
          {"location", errorLocationJson(error.location)}};
}

}  // namespace pickplace
