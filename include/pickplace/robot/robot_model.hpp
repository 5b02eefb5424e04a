#pragma once
// The robot: six revolute joints on a Denavit-Hartenberg chain, their limits, and the frames
// that place the chain in the world and the TCP on the flange. Immutable after construction.
#include <map>
#include <string>
#include <vector>

#include "pickplace/core/error.hpp"
#include "pickplace/core/types.hpp"
#include "pickplace/robot/controller_convention.hpp"

namespace pickplace {

enum class DhConvention {
  /// Craig: row i is RotX(alpha_{i-1}) TransX(a_{i-1}) RotZ(theta_i) TransZ(d_i); joint i turns
  /// about z_i.
  Modified,
  /// Classic: row i is RotZ(theta_i) TransZ(d_i) TransX(a_i) RotX(alpha_i); joint i turns about
  /// z_{i-1}.
  Standard,
};

/// One DH row in SI. In the modified convention alpha and a are alpha_{i-1} and a_{i-1}.
struct DhRow {
  double alpha = 0;         ///< rad
  double a = 0;             ///< m
  double d = 0;             ///< m
  double theta_offset = 0;  ///< rad: theta_i = q_i + theta_offset
};

struct JointLimits {
  double min = -kPiLimit;       ///< rad
  double max = kPiLimit;        ///< rad
  double max_velocity = 1;      ///< rad/s, > 0
  double max_acceleration = 1;  ///< rad/s^2, > 0
  double max_jerk = 1;          ///< rad/s^3, > 0
  static constexpr double kPiLimit = 3.14159265358979323846;
};

struct JointSpec {
  std::string name;
  DhRow dh;
  JointLimits limits;
  /// m: radius of link i's collision model (collision/arm_collision.hpp), the body joint i moves;
  /// 0 = the default, 3 % of the arm's reach (the studio's drawing radius).
  double link_radius = 0;
};

/// Everything that describes a robot, as plain fields. RobotModel validates it once.
struct RobotSpec {
  std::string name;
  DhConvention convention = DhConvention::Modified;
  std::vector<JointSpec> joints;                   ///< exactly kDof
  Pose X_WB = Pose::Identity();                    ///< base B in the world W
  Pose X_FT = Pose::Identity();                    ///< TCP T in the flange F (the last DH frame)
  std::map<std::string, JointVector> named_poses;  ///< "home" at least (q = 0 when absent)
  ControllerConventions controllers;               ///< per export format; empty: none known
  /// Pairs of links (0 base .. 6) whose contact the self-collision check ignores, beyond the
  /// adjacent ones (collision/arm_collision.hpp).
  std::vector<std::array<int, 2>> collision_ignore;
};

class RobotModel {
 public:
  /// Validates the spec: kDof joints, finite values, min <= max, positive velocity,
  /// acceleration and jerk limits, orthonormal frames, named poses within limits. The message
  /// names the joint and the field, e.g. "joint 3 (elbow): max_velocity must be > 0, got -1".
  static Result<RobotModel> create(RobotSpec spec);

  const std::string& name() const { return spec_.name; }
  DhConvention convention() const { return spec_.convention; }
  const JointSpec& joint(int i) const { return spec_.joints[static_cast<size_t>(i)]; }
  const DhRow& dh(int i) const { return joint(i).dh; }
  const JointLimits& limits(int i) const { return joint(i).limits; }
  const Pose& baseFrame() const { return spec_.X_WB; }  ///< X_WB
  const Pose& toolFrame() const { return spec_.X_FT; }  ///< X_FT
  const std::map<std::string, JointVector>& namedPoses() const { return spec_.named_poses; }
  JointVector home() const { return spec_.named_poses.at("home"); }
  const RobotSpec& spec() const { return spec_; }
  /// One DH row packed for the FK hot path: cos and sin of alpha computed once, contiguous.
  struct PackedRow {
    double cos_alpha, sin_alpha, a, d, theta_offset;
  };
  const PackedRow& packedRow(int i) const { return packed_[static_cast<size_t>(i)]; }
  double cosAlpha(int i) const { return packedRow(i).cos_alpha; }
  double sinAlpha(int i) const { return packedRow(i).sin_alpha; }

  JointVector minPositions() const;
  JointVector maxPositions() const;
  JointVector maxVelocities() const;
  JointVector maxAccelerations() const;
  JointVector maxJerks() const;

  /// True when every joint lies within [min - tol, max + tol].
  bool withinLimits(const JointVector& q, double tol = 1e-12) const;

  /// A copy with other base and tool frames (validated the same way).
  Result<RobotModel> withFrames(const Pose& X_WB, const Pose& X_FT) const;

 private:
  explicit RobotModel(RobotSpec spec);
  RobotSpec spec_;
  std::array<PackedRow, kDof> packed_{};
};

}  // namespace pickplace
