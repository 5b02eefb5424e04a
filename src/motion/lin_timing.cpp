// The line planner's nominal timing: the path parameter sigma in [0, 1] driven by a 1-D
// profile (lspb or scurve) under the TCP speed, acceleration and jerk limits and the rotation
// limits, whichever binds.
#include <algorithm>
#include <cmath>

#include "motion/lin_passes.hpp"

namespace pickplace::detail {

Result<NominalTiming> nominalTiming(const LinLine& line, const CartesianLimits& L,
                                    ProfileType type) {
  double v_s = INFINITY, a_s = INFINITY, j_s = INFINITY;
  if (line.length > 0) {
    v_s = std::min(v_s, L.speed / line.length);
    a_s = std::min(a_s, L.acceleration / line.length);
    j_s = std::min(j_s, L.jerk / line.length);
  }
  if (line.angle > 0) {
    v_s = std::min(v_s, L.rotation_speed / line.angle);
    a_s = std::min(a_s, L.rotation_acceleration / line.angle);
    j_s = std::min(j_s, L.rotation_jerk / line.angle);
  }
  NominalTiming timing;
  timing.path = ProfileLimits{v_s, a_s, j_s};
  if (type == ProfileType::Lspb) {
    PICKPLACE_TRY(timing.profile, LspbProfile::minimumTime(0, 1, timing.path));
  } else {
    PICKPLACE_TRY(timing.profile, SCurveProfile::minimumTime(0, 1, timing.path));
  }
  timing.duration = timing.profile.duration();
  return timing;
}

double nominalTime(const Profile& nominal, double sigma, double lo, double hi) {
  for (int it = 0; it < 60 && hi - lo > 1e-12; ++it) {
    const double mid = 0.5 * (lo + hi);
    (nominal.at(mid).position < sigma ? lo : hi) = mid;
  }
  return hi;
}

}  // namespace pickplace::detail
