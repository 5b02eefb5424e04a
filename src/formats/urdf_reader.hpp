#pragma once
// The parts of the URDF reader (private to src/formats): the chain from the root to the tip
// (urdf_read.cpp), the links' geometry and meshes (urdf_geometry.cpp), the limits side file
// (urdf_limits.cpp).
#include <urdf_model/model.h>
#include <map>
#include <string>
#include <vector>

#include "pickplace/core/error.hpp"
#include "pickplace/formats/urdf_file.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace::urdf_reader {

Pose toPose(const urdf::Pose& pose);

/// The chain from the root link to the tip: its joints from root to tip (fixed ones included).
struct UrdfChain {
  std::vector<urdf::JointConstSharedPtr> joints;
  std::string root, tip;
};

/// Fills spec.links: the visual and collision geometry of every link rigid with a frame of the
/// chain, meshes resolved against the URDF's folder and options.mesh_paths (one warning for the
/// meshes not found).
void readLinkGeometry(const urdf::ModelInterface& model, const UrdfChain& chain,
                      const std::string& source, const UrdfOptions& options, RobotSpec& spec,
                      std::vector<std::string>& warnings);

/// Acceleration and jerk (and velocity overrides) per joint name, in SI.
struct SideLimits {
  struct Joint {
    double max_velocity = 0, max_acceleration = 0, max_jerk = 0;  ///< 0: not given
  };
  std::map<std::string, Joint> joints;
  Joint defaults;
};

/// Parses the limits side file (docs/robot-file.md); joint names it gives that the chain does
/// not have are an error (a typo would be silently ignored otherwise).
Result<SideLimits> parseSideLimits(const std::string& text, const std::string& source,
                                   const std::vector<std::string>& chain_joints,
                                   const std::vector<bool>& prismatic);

}  // namespace pickplace::urdf_reader
