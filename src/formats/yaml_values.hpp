#pragma once
// Values that task files and robot files write the same way: the units section, a pose as
// {xyz, rpy}, joint values against a joint's limits. Private to src/formats.
#include <span>
#include <string>
#include <string_view>

#include "formats/yaml_util.hpp"
#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace::yaml {

/// One unit of the file in SI: the length unit in metres, the angle unit in radians.
struct UnitScale {
  double length = 1e-3;      ///< mm unless units.length says m
  double angle = kDegToRad;  ///< deg unless units.angle says rad
  /// The angle unit's name, for messages in the file's own unit.
  const char* angleName() const { return angle == 1.0 ? "rad" : "deg"; }
};

/// An error at the first line when a file holds no document (empty, or comments only):
/// "cell.yaml:1:1: the task file is empty" for `kind` "task".
Result<void> requireDocument(const Context& ctx, const YAML::Node& root, std::string_view kind);

/// The `units: {length, angle}` key of a file's root; mm and deg when absent.
Result<UnitScale> readUnits(const Context& ctx, const YAML::Node& root);

/// How a pose mapping may be written.
struct PoseForm {
  /// The keys it may hold, in the order messages list them: "xyz", "rpy" and those the caller
  /// reads itself ("frame", "branch", place.on's "on").
  std::span<const std::string_view> keys;
  bool xyz_required = false;  ///< otherwise [0, 0, 0]
  Rpy default_rpy{};          ///< when rpy is not written [rad]
};

/// The pose {xyz, rpy} written at `node` in SI, relative to the frame it is written in. Checks
/// the keys first, then xyz, then rpy.
Result<Pose> readXyzRpy(const Context& ctx, const YAML::Node& node, const std::string& field,
                        const UnitScale& scale, const PoseForm& form);

/// Why joint `index` at q [rad] is outside its limits, in the file's angle unit ("joint 5 (j5)
/// at 200 deg is outside its limits [-180, 180] deg"); empty when it is within them (to
/// 1e-12 rad).
std::string outsideLimits(int index, const JointSpec& joint, double q, const UnitScale& scale);

}  // namespace pickplace::yaml
