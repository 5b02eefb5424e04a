// Trajectories: chains of segments, sampling, CSV and JSON. See
// include/pickplace/motion/trajectory.hpp.
#include "pickplace/motion/trajectory.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <nlohmann/json.hpp>

#include "pickplace/kinematics/forward_kinematics.hpp"

namespace pickplace {
namespace {

constexpr double kContinuityTolerance = 1e-8;

const char* kindName(SegmentKind kind) {
  switch (kind) {
    case SegmentKind::Joint:
      return "joint";
    case SegmentKind::Cartesian:
      return "cartesian";
    case SegmentKind::Hold:
      return "hold";
  }
  return "?";
}

}  // namespace

JointState Segment::at(double t_local) const {
  return std::visit(
      [t_local](const auto& m) -> JointState {
        if constexpr (std::is_same_v<std::decay_t<decltype(m)>, HoldSegment>) {
          return m.at(t_local);
        } else {
          return m->at(t_local);
        }
      },
      motion);
}

Result<void> Trajectory::push(Segment segment, const JointVector& q0, const JointVector& qd0,
                              const JointVector& q1, const JointVector& qd1) {
  if (!empty()) {
    for (int i = 0; i < kDof; ++i) {
      if (std::abs(q0[i] - end_q_[i]) > kContinuityTolerance)
        return fail(fmt::format(
            "segment {} ({}) starts at joint {} = {:.9g} rad, but the trajectory ends at {:.9g} "
            "rad",
            segments_.size() + 1, segment.label.empty() ? kindName(segment.kind) : segment.label,
            i + 1, q0[i], end_q_[i]));
      if (std::abs(qd0[i] - end_qd_[i]) > kContinuityTolerance)
        return fail(fmt::format(
            "segment {} ({}) starts with joint {} velocity {:.9g} rad/s, but the trajectory "
            "ends with {:.9g} rad/s",
            segments_.size() + 1, segment.label.empty() ? kindName(segment.kind) : segment.label,
            i + 1, qd0[i], end_qd_[i]));
    }
  }
  segment.start_time = duration();
  segments_.push_back(std::move(segment));
  end_q_ = q1;
  end_qd_ = qd1;
  return {};
}

Result<void> Trajectory::append(JointMove move, std::string label) {
  Segment s;
  s.kind = SegmentKind::Joint;
  s.label = std::move(label);
  s.duration = move.duration;
  const JointVector q0 = move.start(), qd0 = move.startVelocity(), q1 = move.end(),
                    qd1 = move.endVelocity();
  s.motion = std::make_shared<const JointMove>(std::move(move));
  return push(std::move(s), q0, qd0, q1, qd1);
}

Result<void> Trajectory::append(CartesianMove move, std::string label) {
  Segment s;
  s.kind = SegmentKind::Cartesian;
  s.label = std::move(label);
  s.duration = move.duration();
  const JointVector q0 = move.start(), q1 = move.end();
  s.motion = std::make_shared<const CartesianMove>(std::move(move));
  return push(std::move(s), q0, JointVector::Zero(), q1, JointVector::Zero());
}

Result<void> Trajectory::append(PathMove move, std::string label) {
  Segment s;
  s.kind = SegmentKind::Joint;
  s.label = std::move(label);
  s.duration = move.duration();
  const JointVector q0 = move.start(), q1 = move.end();
  s.motion = std::make_shared<const PathMove>(std::move(move));
  return push(std::move(s), q0, JointVector::Zero(), q1, JointVector::Zero());
}

Result<void> Trajectory::appendHold(const JointVector& q, double duration, std::string label) {
  if (!std::isfinite(duration) || duration < 0)
    return fail(fmt::format("hold: duration must be >= 0 s, got {} s", duration));
  if (!q.allFinite()) return fail("hold: the joint values must be finite");
  Segment s;
  s.kind = SegmentKind::Hold;
  s.label = std::move(label);
  s.duration = duration;
  s.motion = HoldSegment{q, duration};
  return push(std::move(s), q, JointVector::Zero(), q, JointVector::Zero());
}

Result<void> Trajectory::appendHold(double duration, std::string label) {
  if (empty()) return fail("hold: the trajectory is empty, so there is no configuration to hold");
  return appendHold(end_q_, duration, std::move(label));
}

Result<void> Trajectory::blendWithPrevious(double overlap_s) {
  if (segments_.size() < 2) return fail("blend: there is no previous segment to blend with");
  Segment& last = segments_.back();
  const Segment& previous = segments_[segments_.size() - 2];
  const double previous_free = previous.duration - previous.overlap;
  if (!std::isfinite(overlap_s) || overlap_s < 0 || overlap_s > last.duration + 1e-12 ||
      overlap_s > previous_free + 1e-12) {
    return fail(fmt::format(
        "blend: an overlap of {:.6g} s does not fit: {} ({:.6g} s left) into {} ({:.6g} s)",
        overlap_s, previous.label, previous_free, last.label, last.duration));
  }
  const JointState previous_end = previous.at(previous.duration);
  const JointState last_start = last.at(0);
  if (previous_end.qd.cwiseAbs().maxCoeff() > kContinuityTolerance ||
      last_start.qd.cwiseAbs().maxCoeff() > kContinuityTolerance) {
    return fail(fmt::format("blend: {} and {} must meet at rest", previous.label, last.label));
  }
  last.start_time -= overlap_s - last.overlap;
  last.overlap = overlap_s;
  return {};
}

JointState Trajectory::stateIn(size_t index, double t) const {
  const Segment& segment = segments_[index];
  JointState state = segment.at(t - segment.start_time);
  if (index == 0 || segment.overlap <= 0) return state;
  const Segment& previous = segments_[index - 1];
  const double t_previous = t - previous.start_time;
  if (t_previous >= previous.duration) return state;
  // Velocity superposition: the previous move's remaining displacement is added.
  const JointState tail = previous.at(t_previous);
  state.q += tail.q - segment.at(0).q;
  state.qd += tail.qd;
  state.qdd += tail.qdd;
  state.qddd += tail.qddd;
  return state;
}

double Trajectory::duration() const {
  return empty() ? 0.0 : segments_.back().endTime();
}

JointVector Trajectory::start() const {
  return segments_.front().at(0).q;
}
JointVector Trajectory::end() const {
  return end_q_;
}
JointVector Trajectory::endVelocity() const {
  return end_qd_;
}

int Trajectory::segmentAt(double t) const {
  if (segments_.empty()) return -1;
  // The last segment whose start is <= t (the later one at a boundary).
  auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                             [](double value, const Segment& s) { return value < s.start_time; });
  if (it == segments_.begin()) return 0;
  int index = static_cast<int>(std::distance(segments_.begin(), it)) - 1;
  // Zero-length segments at a boundary: the later is taken, consistent with "at the start".
  return index;
}

TrajectoryState Trajectory::at(double t) const {
  TrajectoryState out;
  out.t = t;
  out.segment = segmentAt(t);
  const auto index = static_cast<size_t>(out.segment);
  const Segment& s = segments_[index];
  if (t >= duration() && out.segment == static_cast<int>(segments_.size()) - 1) {
    // The exact end of the trajectory: the end state of the last segment.
    out.joints = s.at(std::min(t - s.start_time, s.duration));
    if (t > duration()) out.joints = s.at(t - s.start_time);
    return out;
  }
  out.joints = stateIn(index, t);
  return out;
}

Result<std::vector<TrajectorySample>> sampleTrajectory(const RobotModel& model,
                                                       const Trajectory& trajectory, double dt) {
  if (!std::isfinite(dt) || dt <= 0)
    return fail(fmt::format("sampling period must be > 0 s, got {} s", dt));
  if (trajectory.empty()) return fail("cannot sample an empty trajectory");
  const double T = trajectory.duration();
  const double count = std::floor(T / dt);
  if (count > 5e7)
    return fail(fmt::format("{} s at {} s would give more than 50 million samples", T, dt));
  std::vector<TrajectorySample> out;
  out.reserve(static_cast<size_t>(count) + 2);
  auto add = [&](double t) {
    const TrajectoryState s = trajectory.at(t);
    TrajectorySample row;
    row.t = t;
    row.segment = s.segment;
    row.q = s.joints.q;
    row.qd = s.joints.qd;
    row.qdd = s.joints.qdd;
    row.qddd = s.joints.qddd;
    row.X_WT = forwardKinematics(model, row.q);
    out.push_back(row);
  };
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (t >= T - 1e-9) break;
    add(t);
  }
  add(T);
  return out;
}

SampleCsvWriter::SampleCsvWriter(const CsvOptions& options)
    : tcp_(options.tcp), jerk_(options.jerk), segment_(options.segment) {
  auto header = std::back_inserter(out_);
  fmt::format_to(header, "t");
  for (const char* prefix : {"q", "qd", "qdd"})
    for (int i = 1; i <= kDof; ++i) fmt::format_to(header, ",{}{}", prefix, i);
  if (tcp_) fmt::format_to(header, ",tcp_x,tcp_y,tcp_z,tcp_qw,tcp_qx,tcp_qy,tcp_qz");
  if (jerk_)
    for (int i = 1; i <= kDof; ++i) fmt::format_to(header, ",qddd{}", i);
  if (segment_) fmt::format_to(header, ",segment");
  for (const ExtraColumn& c : options.extra) fmt::format_to(header, ",{}", c.name);
  fmt::format_to(header, "\n");
}

void SampleCsvWriter::beginRow(const TrajectorySample& s) {
  auto it = std::back_inserter(out_);
  fmt::format_to(it, "{}", s.t);
  for (const JointVector* v : {&s.q, &s.qd, &s.qdd})
    for (int i = 0; i < kDof; ++i) fmt::format_to(it, ",{}", (*v)[i]);
  if (tcp_) {
    const Vector3 p = s.X_WT.translation();
    Quaternion quat(s.X_WT.linear());
    // q and -q are the same rotation: keep the sign of the sample before (the first with
    // w >= 0), so that the columns are continuous and can be interpolated.
    if (quat.coeffs().dot(previous_.coeffs()) < 0) quat.coeffs() *= -1;
    previous_ = quat;
    fmt::format_to(it, ",{},{},{},{},{},{},{}", p.x(), p.y(), p.z(), quat.w(), quat.x(), quat.y(),
                   quat.z());
  }
  if (jerk_)
    for (int i = 0; i < kDof; ++i) fmt::format_to(it, ",{}", s.qddd[i]);
  if (segment_) fmt::format_to(it, ",{}", s.segment);
}

void SampleCsvWriter::cell(double value) {
  fmt::format_to(std::back_inserter(out_), ",{}", value);
}

void SampleCsvWriter::cell(int value) {
  fmt::format_to(std::back_inserter(out_), ",{}", value);
}

void SampleCsvWriter::cell(const std::string& value) {
  out_.push_back(',');
  out_ += value;
}

Result<std::string> samplesToCsv(const std::vector<TrajectorySample>& samples,
                                 const CsvOptions& options) {
  for (const ExtraColumn& c : options.extra)
    if (c.values.size() != samples.size())
      return fail(fmt::format("csv column {} has {} values for {} samples", c.name, c.values.size(),
                              samples.size()));
  SampleCsvWriter writer(options);
  for (size_t k = 0; k < samples.size(); ++k) {
    writer.beginRow(samples[k]);
    for (const ExtraColumn& c : options.extra) writer.cell(c.values[k]);
    writer.endRow();
  }
  return writer.text();
}

std::string samplesToJson(const Trajectory& trajectory,
                          const std::vector<TrajectorySample>& samples, double dt) {
  using nlohmann::json;
  auto vec = [](const JointVector& v) {
    json a = json::array();
    for (int i = 0; i < kDof; ++i) a.push_back(v[i]);
    return a;
  };
  json j;
  j["units"] = {{"t", "s"},        {"q", "rad"},      {"qd", "rad/s"}, {"qdd", "rad/s^2"},
                {"position", "m"}, {"duration", "s"}, {"dt", "s"}};
  j["duration"] = trajectory.duration();
  j["dt"] = dt;
  j["count"] = samples.size();
  json segments = json::array();
  for (const Segment& s : trajectory.segments())
    segments.push_back({{"kind", kindName(s.kind)},
                        {"label", s.label},
                        {"start", s.start_time},
                        {"duration", s.duration}});
  j["segments"] = segments;
  json t = json::array(), q = json::array(), qd = json::array(), qdd = json::array(),
       pos = json::array(), quat = json::array(), seg = json::array();
  for (const TrajectorySample& s : samples) {
    t.push_back(s.t);
    q.push_back(vec(s.q));
    qd.push_back(vec(s.qd));
    qdd.push_back(vec(s.qdd));
    const Vector3 p = s.X_WT.translation();
    pos.push_back({p.x(), p.y(), p.z()});
    Quaternion r(s.X_WT.linear());
    if (r.w() < 0) r.coeffs() *= -1;
    quat.push_back({r.w(), r.x(), r.y(), r.z()});
    seg.push_back(s.segment);
  }
  j["t"] = std::move(t);
  j["q"] = std::move(q);
  j["qd"] = std::move(qd);
  j["qdd"] = std::move(qdd);
  j["segment"] = std::move(seg);
  j["tcp"] = {{"position", std::move(pos)}, {"quaternion", std::move(quat)}};
  return j.dump();
}

}  // namespace pickplace
