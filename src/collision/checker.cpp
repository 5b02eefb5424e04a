#include "pickplace/collision/checker.hpp"

#include <algorithm>
#include <cmath>

#include "core/pose_product.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"

namespace pickplace {
namespace {

/// Below this a line's displacement bound counts as no motion, m: the halving stops there.
constexpr double kMinDisplacement = 1e-7;
constexpr int kMaxDepth = 40;

}  // namespace

double motionMargin(const ArmCheckResult& result, const ArmCheckOptions& options,
                    const ArmQuery& checked_with) {
  // Against the cell: a pair at signed distance s touches deeper than its tolerance only after
  // a point moved s + tolerance.
  const double margin = std::min(checked_with.distance_cutoff, result.contact_margin);
  // The arm against itself: both sides move, each by at most the bound.
  const double self = std::min(checked_with.self_distance_cutoff, result.self_signed_clearance);
  return std::min(margin, (self + options.object_tolerance) / 2);
}

SegmentCheck checkSegment(const ArmCollisionChecker& arm, const RobotModel& robot,
                          const ArmQuery& query, const Pose& X_TO, const JointVector& q0,
                          const JointVector& q1, const ArmCheckResult* at_q0, SegmentEnd end) {
  SegmentCheck answer;
  const double held_reach = arm.heldReach(query.held, X_TO);
  LinkFrames frames;
  ArmQuery at = query;
  auto checkAt = [&](const JointVector& q, double cutoff, ArmCheckResult& result) {
    computeLinkFrames(robot, q, frames);
    at = query;
    at.distance_cutoff = cutoff;
    // The arm against itself only as far as the piece's motion needs.
    at.self_distance_cutoff = std::min(query.self_distance_cutoff, cutoff);
    at.distances_as_bounds = true;  // margins only
    at.margin_only = true;
    Pose X_WG = Pose::Identity();
    if (query.held >= 0) {
      X_WG = frames.tcp() * X_TO;
      at.X_WG_held = &X_WG;
    }
    arm.check(frames, at, result);
    ++answer.checks;
  };
  // Halving with an explicit stack: [q0, q1] with the margin known at q0. A check with cutoff 2 d
  // leaves a margin of at least d on the pairs it does not measure (halved for self pairs).
  struct Piece {
    JointVector a, b;
    double s0, s1;
    double margin_a;
    int depth;
  };
  std::array<Piece, kMaxDepth + 2> stack;
  size_t top = 0;
  ArmCheckResult result;
  const double bound = arm.displacementBound(q0, q1, held_reach);
  double margin0 = 0;
  if (at_q0 != nullptr) {
    margin0 = motionMargin(*at_q0, arm.options(), query);
    if (!at_q0->hits.empty()) {
      answer.free = false;
      answer.q = q0;
      answer.at = *at_q0;
      return answer;
    }
  } else {
    checkAt(q0, 2 * bound, result);
    if (!result.hits.empty()) {
      answer.free = false;
      answer.q = q0;
      answer.at = std::move(result);
      return answer;
    }
    margin0 = motionMargin(result, arm.options(), at);
  }
  stack[top++] = {q0, q1, 0, 1, margin0, 0};
  while (top > 0) {
    const Piece piece = stack[--top];
    const double d = arm.displacementBound(piece.a, piece.b, held_reach);
    if (piece.margin_a > d || d < kMinDisplacement) continue;
    // The end: checked, and enough margin there covers the piece as well.
    const JointVector mid = (piece.a + piece.b) / 2;
    const double s_mid = (piece.s0 + piece.s1) / 2;
    checkAt(mid, 2 * d, result);
    if (!result.hits.empty()) {
      answer.free = false;
      answer.s = s_mid;
      answer.q = mid;
      answer.at = std::move(result);
      return answer;
    }
    const double margin_mid = motionMargin(result, arm.options(), at);
    if (piece.depth >= kMaxDepth) continue;
    // The later half first on the stack, so the earlier half is looked at first.
    stack[top++] = {mid, piece.b, s_mid, piece.s1, margin_mid, piece.depth + 1};
    stack[top++] = {piece.a, mid, piece.s0, s_mid, piece.margin_a, piece.depth + 1};
  }
  if (end == SegmentEnd::LeftToCaller) return answer;
  // The far end itself.
  checkAt(q1, 0, result);
  if (!result.hits.empty()) {
    answer.free = false;
    answer.s = 1;
    answer.q = q1;
    answer.at = std::move(result);
  }
  return answer;
}

CollisionChecker::CollisionChecker(const RobotModel& robot, const Cell& cell,
                                   const ToolGeometry& tool, const HeldObject& held,
                                   ArmCheckOptions options)
    : robot_(robot), held_(held), arm_(robot, cell, tool, options) {
  held_reach_ = arm_.heldReach(held.object, held.X_TO);
}

ArmQuery CollisionChecker::query(double cutoff, const Pose* X_WG_held) const {
  ArmQuery q;
  q.held = held_.object;
  q.gripped = held_.gripped;
  q.gripper_closed = held_.gripper_closed.value_or(held_.object >= 0 ? 1.0 : 0.0);
  q.distance_cutoff = cutoff;
  q.X_WG_held = X_WG_held;
  return q;
}

ArmCheckResult CollisionChecker::checkWith(const JointVector& q, double cutoff, Measure measure,
                                           JointVector* lever_arms) const {
  LinkFrames frames;
  computeLinkFrames(robot_, q, frames);
  Pose X_WG = Pose::Identity();
  if (held_.object >= 0) X_WG = frames.tcp() * held_.X_TO;
  ArmQuery at = query(cutoff, held_.object >= 0 ? &X_WG : nullptr);
  at.distances_as_bounds = measure != Measure::Exact;
  at.hit_depths_as_bounds = measure == Measure::HitsBounded;
  at.contact_sign_only = measure == Measure::HitsBounded;
  // The router halves the arm's distance to itself (both sides move): measured twice as far, so
  // that an answer beyond the cutoff is one for the halved distance as well.
  if (measure == Measure::HitsBounded) at.self_distance_cutoff = 2 * cutoff;
  at.lever_arms = lever_arms;
  ArmCheckResult result;
  arm_.check(frames, at, result);
  return result;
}

ArmCheckResult CollisionChecker::check(const JointVector& q, double cutoff) const {
  return checkWith(q, cutoff, Measure::Exact);
}

ArmCheckResult CollisionChecker::checkBounds(const JointVector& q, double cutoff) const {
  return checkWith(q, cutoff, Measure::Bounds);
}

ArmCheckResult CollisionChecker::checkClearance(const JointVector& q, double cutoff,
                                                JointVector* lever_arms) const {
  return checkWith(q, cutoff, Measure::HitsBounded, lever_arms);
}

bool CollisionChecker::collides(const JointVector& q) const {
  LinkFrames frames;
  computeLinkFrames(robot_, q, frames);
  Pose X_WG;  // read only when an object is held
  if (held_.object >= 0) X_WG = composed(frames.tcp(), held_.X_TO);
  ArmQuery at = query(0, held_.object >= 0 ? &X_WG : nullptr);
  at.first_hit = true;
  at.distances_as_bounds = true;
  thread_local ArmCheckResult result;  // its hits keep their storage from call to call
  arm_.check(frames, at, result);
  return !result.hits.empty();
}

double CollisionChecker::clearance(const JointVector& q) const {
  const ArmCheckResult result = check(q);
  return std::min(result.signed_clearance, result.self_signed_clearance);
}

SegmentCheck CollisionChecker::checkSegment(const JointVector& q0, const JointVector& q1) const {
  return pickplace::checkSegment(arm_, robot_, query(0, nullptr), held_.X_TO, q0, q1);
}

bool CollisionChecker::segmentFree(const JointVector& q0, const JointVector& q1) const {
  return checkSegment(q0, q1).free;
}

double CollisionChecker::displacementBound(const JointVector& q0, const JointVector& q1) const {
  return arm_.displacementBound(q0, q1, held_reach_);
}

}  // namespace pickplace
