#pragma once
// The value types every 1-D motion profile shares: its state at an instant, the limits it
// honours, the peaks it reaches, and the profile kinds by name. SI units (the position is
// whatever the caller moves: rad for a joint, a path parameter for a line).
#include <cstdint>
#include <limits>
#include <string_view>

#include "pickplace/core/error.hpp"

namespace pickplace {

/// The state of a 1-D profile at one instant.
struct ProfileState {
  double position = 0;      ///< [u]
  double velocity = 0;      ///< [u/s]
  double acceleration = 0;  ///< [u/s^2]
  double jerk = 0;          ///< [u/s^3]
};

/// Bounds on the magnitudes; infinity means "not limited". All must be > 0.
struct ProfileLimits {
  double max_velocity = std::numeric_limits<double>::infinity();
  double max_acceleration = std::numeric_limits<double>::infinity();
  double max_jerk = std::numeric_limits<double>::infinity();
};

/// The largest magnitudes a profile reaches over [0, duration()] (exact, not sampled).
struct ProfilePeaks {
  double velocity = 0;
  double acceleration = 0;
  double jerk = 0;
};

enum class ProfileType : std::uint8_t { Cubic, Quintic, Lspb, SCurve };

/// "cubic", "quintic", "lspb", "scurve".
std::string_view profileTypeName(ProfileType type);
/// Accepts the names above (and "trapezoid" for lspb, "s-curve" for scurve).
Result<ProfileType> parseProfileType(std::string_view text);

}  // namespace pickplace
