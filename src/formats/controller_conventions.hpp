#pragma once
// The robot file's `controllers:` section (docs/robot-file.md): per export format, the
// controller's joint zeros and signs, base and flange frames and joint names. Private to
// src/formats; robot_file.cpp calls it.
#include <yaml-cpp/yaml.h>

#include <functional>
#include <string_view>

#include "formats/yaml_util.hpp"
#include "pickplace/robot/controller_convention.hpp"

namespace pickplace {

/// Reads a {xyz, rpy} frame in the robot file's units (robot_file.cpp's reader).
using FrameReader = std::function<Result<Pose>(const YAML::Node&, std::string_view field)>;

/// `controllers: {urscript: {joint_zero, joint_sign, base, flange, joint_names, source}, ...}`,
/// angles in the file's angle unit (`angle_scale` to rad). Refused: a key that is not an export
/// format, unknown fields, signs other than 1 and -1, lists not of six, empty or repeated names.
Result<ControllerConventions> readControllerConventions(const YAML::Node& node,
                                                        const yaml::Context& ctx,
                                                        double angle_scale,
                                                        const FrameReader& read_frame);

}  // namespace pickplace
