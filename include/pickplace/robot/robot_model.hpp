#pragma once
// The robot: six joints on a serial chain, their limits, and the frames that place the chain in
// the world and the TCP on the flange. The chain is written either as Denavit-Hartenberg rows
// (robot YAML; six revolute joints) or as a general chain (URDF: per joint a fixed transform
// and an axis, revolute or prismatic). A DH model also carries its chain, converted once, so
// code that reads the chain works for both. Immutable after construction.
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

enum class JointType { Revolute, Prismatic };

/// One joint of a general serial chain: X_{i-1,i}(q) = origin * Motion(q), where Motion turns
/// about `axis` by q (revolute, q in rad) or moves along it by q (prismatic, q in m). Frame 0 is
/// the base frame B; frame i moves with joint i (for a URDF: joint i's child link frame).
struct ChainJoint {
  Pose origin = Pose::Identity();   ///< joint frame i at q = 0 in frame i-1
  Vector3 axis = Vector3::UnitZ();  ///< unit, in frame i
  JointType type = JointType::Revolute;
};

/// The shape of a link's visual or collision geometry (URDF `<geometry>`), in SI.
struct LinkShape {
  enum class Kind { Box, Cylinder, Sphere, Mesh };
  Kind kind = Kind::Box;
  Pose origin = Pose::Identity();   ///< the shape in its link's frame
  Vector3 size = Vector3::Zero();   ///< m: box edges
  double radius = 0;                ///< m: cylinder, sphere
  double length = 0;                ///< m: cylinder (along its z axis)
  std::string mesh_uri;             ///< the mesh as the file names it (package://, relative, ...)
  std::string mesh_path;            ///< the file it resolved to; empty when not on this machine
  Vector3 scale = Vector3::Ones();  ///< mesh scale per axis
  std::array<double, 4> rgba{0.7, 0.7, 0.7, 1.0};  ///< visual colour where the file gives one
};

/// The geometry of one link, on the chain frame it moves with.
struct LinkGeometry {
  std::string name;                      ///< the link's name (URDF)
  int frame = 0;                         ///< 0: the base frame B; i in 1..6: LinkFrames::X_W[i]
  Pose X_frame_link = Pose::Identity();  ///< the link's frame in that chain frame
  std::vector<LinkShape> visual, collision;
};

struct JointSpec {
  std::string name;
  DhRow dh;          ///< the DH row (DH models only)
  ChainJoint chain;  ///< the joint in the chain; for a DH model converted from `dh`
  JointLimits limits;
  /// m: radius of link i's collision model (collision/arm_collision.hpp), the body joint i moves;
  /// 0 = the default, 3 % of the arm's reach (the studio's drawing radius).
  double link_radius = 0;
};

/// How the chain is written: DH rows (JointSpec::dh) or a general chain (JointSpec::chain).
enum class ChainForm { Dh, General };

/// Everything that describes a robot, as plain fields. RobotModel validates it once.
struct RobotSpec {
  std::string name;
  ChainForm form = ChainForm::Dh;
  DhConvention convention = DhConvention::Modified;  ///< DH models only
  std::vector<JointSpec> joints;                     ///< exactly kDof
  Pose X_WB = Pose::Identity();                      ///< base B in the world W
  Pose X_FT = Pose::Identity();                      ///< TCP T in the flange F (the last DH frame)
  std::map<std::string, JointVector> named_poses;    ///< "home" at least (q = 0 when absent)
  ControllerConventions controllers;                 ///< per export format; empty: none known
  /// The flange F in joint frame 6 (general chains: the fixed joints up to the tip link). A DH
  /// model computes it (identity for modified DH, the last row's d, a, alpha for standard).
  Pose X_6F = Pose::Identity();
  /// Visual and collision geometry per link (URDF); empty for DH models.
  std::vector<LinkGeometry> links;
  /// Where the model was read from (a URDF's path) and the file's names for the chain, for
  /// messages and export; empty for DH files.
  std::string source_file;
  std::string root_link, tip_link;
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
  /// True when the chain is written as DH rows (dh(), convention() and the DH FK path apply).
  bool hasDh() const { return spec_.form == ChainForm::Dh; }
  DhConvention convention() const { return spec_.convention; }
  const ChainJoint& chainJoint(int i) const { return joint(i).chain; }
  bool isPrismatic(int i) const { return chainJoint(i).type == JointType::Prismatic; }
  const Pose& flangeInLastJoint() const { return spec_.X_6F; }  ///< X_6F
  /// m: the sum of the chain's fixed lengths (DH: |a| + |d| per row), the arm's size scale.
  double chainLength() const { return chain_length_; }
  /// m: the sum of the chain's link lengths (DH: hypot(a, d) per row), a bound on the reach
  /// of revolute chains.
  double reachBound() const { return reach_bound_; }
  const JointSpec& joint(int i) const { return spec_.joints[static_cast<size_t>(i)]; }
  const DhRow& dh(int i) const { return joint(i).dh; }
  const JointLimits& limits(int i) const { return joint(i).limits; }
  const Pose& baseFrame() const { return spec_.X_WB; }  ///< X_WB
  const Pose& toolFrame() const { return spec_.X_FT; }  ///< X_FT
  /// True when X_FT is exactly the identity (no tool: the TCP at the flange).
  bool toolIsFlange() const { return tool_is_flange_; }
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
  /// One general-chain joint packed for the FK path: the origin as R and p, the axis, and for
  /// an axis along x, y or z of its frame the two columns a turn about it mixes.
  struct PackedJoint {
    Rotation R;
    Vector3 p;
    Vector3 axis;
    bool prismatic = false;
    int u = -1, v = -1;  ///< a turn about +e_k by q mixes columns u, v; -1: a general axis
    double sign = 1;     ///< -1 for an axis along -e_k
  };
  const PackedJoint& packedJoint(int i) const { return packed_joints_[static_cast<size_t>(i)]; }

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
  std::array<PackedJoint, kDof> packed_joints_{};
  double chain_length_ = 0, reach_bound_ = 0;
  bool tool_is_flange_ = false;
};

/// The DH rows of a spec as a general chain (ChainJoint per joint and X_6F): the same FK to
/// rounding. Used by RobotModel for DH models, and by tests and export.
void dhToChain(DhConvention convention, std::vector<JointSpec>& joints, Pose& X_6F);

/// A copy of a model written as a general chain (form General), e.g. to check both FK paths.
Result<RobotModel> asGeneralChain(const RobotModel& model);

}  // namespace pickplace
