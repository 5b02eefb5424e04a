#pragma once
// How the planner's and the simulator's sentences write quantities.
#include <fmt/format.h>

#include <string>

namespace pickplace {

/// A length for people: "12.3 mm" (metres in).
inline std::string mm(double metres) {
  return fmt::format("{:.1f} mm", metres * 1e3);
}

}  // namespace pickplace

namespace pickplace {

/// A contact as the planner and the simulator say it: "task 1 (pick cube): link 3 (j3) hits
/// obstacle 'post' (penetration 12.0 mm) at t = 1.234 s in stage 'above place' (in contact from
/// t = 1.200 s)".
inline std::string hitSentence(const std::string& context, const std::string& part,
                               const std::string& body, double depth, double t,
                               const std::string& stage_name, double first_t) {
  std::string message = fmt::format("{}: {} hits {} (penetration {}) at t = {:.3f} s in stage '{}'",
                                    context, part, body, mm(depth), t, stage_name);
  if (t > first_t) message += fmt::format(" (in contact from t = {:.3f} s)", first_t);
  return message;
}

}  // namespace pickplace
