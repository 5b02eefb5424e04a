#pragma once
// A timed joint trajectory: a chain of segments (PTP, LIN, holds) played back to back, its
// sampling at a fixed period, and CSV/JSON export. SI units throughout (s, rad, m).
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "pickplace/core/error.hpp"
#include "pickplace/core/types.hpp"
#include "pickplace/motion/cartesian_move.hpp"
#include "pickplace/motion/joint_move.hpp"
#include "pickplace/motion/path_move.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace {

/// Standing still at q for a duration (gripper actions, waits).
struct HoldSegment {
  JointVector q = JointVector::Zero();
  double duration = 0;  ///< s, >= 0
  JointState at(double /*t*/) const {
    JointState s;
    s.q = q;
    return s;
  }
};

enum class SegmentKind : std::uint8_t { Joint, Cartesian, Hold };

struct Segment {
  SegmentKind kind = SegmentKind::Hold;
  std::string label;      ///< free text, e.g. the planner's stage name "approach pick"
  double start_time = 0;  ///< s from the start of the trajectory
  double duration = 0;    ///< s
  /// s this segment starts before the previous one ends (a blend, Trajectory::blendWithPrevious):
  /// over that time the two moves run at once, their velocities added.
  double overlap = 0;
  /// Shared, so copying a trajectory is cheap; the moves are immutable once appended.
  /// A PathMove (a routed joint path timed as one path) is a joint segment too.
  std::variant<std::shared_ptr<const JointMove>, std::shared_ptr<const CartesianMove>, HoldSegment,
               std::shared_ptr<const PathMove>>
      motion;
  double endTime() const { return start_time + duration; }
  JointState at(double t_local) const;
};

/// State of the trajectory at one instant.
struct TrajectoryState {
  double t = 0;      ///< s
  int segment = -1;  ///< index of the segment t falls in (the later one at a boundary)
  JointState joints;
};

/// One row of a sampled trajectory.
struct TrajectorySample {
  double t = 0;                            ///< s
  int segment = -1;                        ///< segment index
  JointVector q = JointVector::Zero();     ///< rad
  JointVector qd = JointVector::Zero();    ///< rad/s
  JointVector qdd = JointVector::Zero();   ///< rad/s^2
  JointVector qddd = JointVector::Zero();  ///< rad/s^3
  Pose X_WT = Pose::Identity();            ///< TCP in the world (forward kinematics of q)
};

class Trajectory {
 public:
  /// Appends back to back. The first segment sets the start; every later one must start
  /// where the previous ends (positions to 1e-8 rad, velocities to 1e-8 rad/s), else an error
  /// naming the joint.
  Result<void> append(JointMove move, std::string label = {});
  Result<void> append(CartesianMove move, std::string label = {});
  Result<void> append(PathMove move, std::string label = {});  ///< kind Joint, rest to rest
  Result<void> appendHold(const JointVector& q, double duration, std::string label = {});
  /// Holds the current end configuration (error on an empty trajectory).
  Result<void> appendHold(double duration, std::string label = {});
  /// Starts the last segment `overlap_s` earlier, while the one before it still runs: over the
  /// overlap the state is the sum of both moves' displacements and derivatives (velocity
  /// superposition, as KUKA and Pilz blend). Both must meet at rest, and the overlap may take
  /// at most what is left of the previous segment after its own overlap and at most the last
  /// segment's duration, so that no more than two segments ever run at once; else an error.
  Result<void> blendWithPrevious(double overlap_s);

  bool empty() const { return segments_.empty(); }
  double duration() const;
  const std::vector<Segment>& segments() const { return segments_; }
  JointVector start() const;  ///< @pre !empty()
  JointVector end() const;    ///< @pre !empty()
  JointVector endVelocity() const;

  /// State at t; before 0 the start, after the end the end (at rest unless the last segment
  /// ends moving). @pre !empty()
  TrajectoryState at(double t) const;
  /// Index of the segment containing t (the later one at a boundary), clamped to the ends.
  int segmentAt(double t) const;
  /// State at t of segment `index` (the one segmentAt(t) gives), with the previous segment's
  /// part added where the two overlap. @pre index valid
  JointState stateIn(size_t index, double t) const;

 private:
  Result<void> push(Segment segment, const JointVector& q0, const JointVector& qd0,
                    const JointVector& q1, const JointVector& qd1);
  std::vector<Segment> segments_;
  JointVector end_q_ = JointVector::Zero(), end_qd_ = JointVector::Zero();
};

/// At most this many samples of one trajectory sampled into memory (`traj`, about 0.3 GB).
inline constexpr double kMaxTrajectorySamples = 1e6;

/// Samples at t = 0, dt, 2 dt, ... and always at the end: when dt does not divide the duration
/// the last sample falls at the end (no sample closer than 1e-9 s to it is doubled). The TCP pose
/// is the forward kinematics of q. Error for dt <= 0, non-finite, or an empty trajectory.
Result<std::vector<TrajectorySample>> sampleTrajectory(const RobotModel& model,
                                                       const Trajectory& trajectory, double dt);

/// A further CSV column: a name and one cell per sample (already formatted).
struct ExtraColumn {
  std::string name;
  std::vector<std::string> values;
};

struct CsvOptions {
  /// Append tcp_x,tcp_y,tcp_z [m] and tcp_qw,tcp_qx,tcp_qy,tcp_qz (unit quaternion, its sign
  /// continuous from sample to sample: the first with the sign of w >= 0 when w != 0).
  bool tcp = true;
  /// Append qddd1..qddd6 [rad/s^3].
  bool jerk = false;
  /// Append a `segment` column (index).
  bool segment = false;
  std::vector<ExtraColumn> extra;  ///< each with exactly one value per sample
};

/// CSV, SI units: header `t,q1,...,q6,qd1,...,qd6,qdd1,...,qdd6`, then the optional columns in
/// the order tcp, jerk, segment, extra. Numbers in the shortest form that reads back exactly.
/// Error when an extra column has the wrong number of values.
Result<std::string> samplesToCsv(const std::vector<TrajectorySample>& samples,
                                 const CsvOptions& options = {});

/// The same CSV written a row at a time, for samples evaluated on demand (a plan's): the header
/// with the extra columns' names (`options.extra`'s values are not used), then per row its
/// standard columns, one cell per extra column, and the row's end.
class SampleCsvWriter {
 public:
  explicit SampleCsvWriter(const CsvOptions& options);
  void beginRow(const TrajectorySample& s);
  void cell(double value);
  void cell(int value);
  void cell(const std::string& value);
  void endRow() { out_.push_back('\n'); }
  const std::string& text() const { return out_; }

 private:
  bool tcp_, jerk_, segment_;
  Quaternion previous_{1, 0, 0, 0};  ///< the last row's TCP quaternion (its sign is kept)
  std::string out_;
};

/// JSON, SI units:
/// {"units": {"t": "s", "q": "rad", "qd": "rad/s", "qdd": "rad/s^2", "position": "m"},
///  "duration": T, "dt": dt, "count": n,
///  "segments": [{"kind": "joint"|"cartesian"|"hold", "label", "start", "duration"}],
///  "t": [...], "q": [[6]...], "qd": [[6]...], "qdd": [[6]...], "segment": [index...],
///  "tcp": {"position": [[3]...], "quaternion": [[w,x,y,z]...]}}
std::string samplesToJson(const Trajectory& trajectory,
                          const std::vector<TrajectorySample>& samples, double dt);

}  // namespace pickplace
