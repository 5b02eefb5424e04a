#pragma once
// The 2 pi representatives of a revolute joint's angle within its limits, for the 8 branches of
// the closed form at once: the raw closed form gives angles in [-pi, pi], and a joint whose
// range exceeds a turn holds q and q +- 2 pi (IkSolver lists every combination).
#include <array>

#include "pickplace/robot/robot_model.hpp"

namespace pickplace::detail {

inline constexpr int kMaxRepresentatives = 3;
inline constexpr int kRepresentativeLanes = 8;   ///< one per branch of the closed form
inline constexpr double kLimitTolerance = 1e-9;  ///< rad: round-off at a limit counts as inside

/// Per joint, what `representatives` needs, worked out once.
struct JointRange {
  double lo = 0, hi = 0;              ///< rad
  bool one_turn_around_zero = false;  ///< lo <= -pi and hi >= pi and hi - lo <= 2 pi
  bool narrow = false;                ///< hi - lo < 2 pi: at most one representative
  bool within_one_turn = false;       ///< narrow and -pi <= lo, hi <= pi
  /// lo <= -pi, hi >= pi, wider than a turn but within +-3 pi: q is always inside, q +- 2 pi
  /// may be, nothing else.
  bool wide_around_zero = false;
  int max_reps = 1;
};

JointRange jointRange(const JointLimits& limits);

/// Left uninitialised until `representatives` fills it: it is scratch on the hot path.
struct Representatives {
  /// value[k][lane]: the k-th representative, nearest to the reference first, then outwards by
  /// distance; when none is inside the limits, value[0] is the one nearest to the range.
  /// Only the first count[lane] are set.
  std::array<std::array<double, kRepresentativeLanes>, kMaxRepresentatives> value;
  std::array<int, kRepresentativeLanes> count;  ///< how many (1 when none is inside)
  int inside;                                   ///< bit lane: value[0] is within the limits
  int several;                                  ///< bit lane: count > 1
};

/// The representatives of q[lane] in [-pi, pi] within r, for every lane. A range of one turn
/// or less holds one (-pi and +pi at its ends are the same angle: the one nearer to ref).
/// Branch-free in the lanes; a range of one turn around zero or a narrow one costs a
/// comparison per lane when every angle is plainly inside.
void representatives(const std::array<double, kRepresentativeLanes>& q, const JointRange& r,
                     double ref, Representatives& out);

}  // namespace pickplace::detail
