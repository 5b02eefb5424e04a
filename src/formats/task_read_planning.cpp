// The `planning` section: routing of joint moves around what they would hit (docs/routing.md).
#include <fmt/format.h>

#include <cmath>

#include "formats/task_reader.hpp"

namespace pickplace::task_reader {

Result<void> readPlanning(Draft& draft, const YAML::Node& root) {
  const YAML::Node planning = root["planning"];
  if (!planning) return {};
  PICKPLACE_CHECK(draft.ctx.requireMap(planning, "planning"));
  PICKPLACE_CHECK(draft.ctx.checkKeys(planning, "planning",
                                      {"avoid_collisions", "clearance", "seed", "time_limit"}));
  PlanningSettings& out = draft.planning;
  if (const YAML::Node avoid = planning["avoid_collisions"]) {
    PICKPLACE_TRY(out.avoid_collisions, draft.ctx.boolean(avoid, "planning.avoid_collisions"));
  }
  if (const YAML::Node clearance = planning["clearance"]) {
    PICKPLACE_TRY(const double value, draft.ctx.number(clearance, "planning.clearance"));
    if (!(value >= 0)) {
      return draft.ctx.error(clearance, "planning.clearance",
                             fmt::format("must be >= 0, got {:g}", value));
    }
    out.clearance = value * draft.scale.length;
  }
  if (const YAML::Node seed = planning["seed"]) {
    PICKPLACE_TRY(const double value, draft.ctx.number(seed, "planning.seed"));
    if (!(value >= 0 && value <= 4294967295.0 && value == std::floor(value))) {
      return draft.ctx.error(
          seed, "planning.seed",
          fmt::format("must be a whole number in [0, 4294967295], got {:g}", value));
    }
    out.seed = static_cast<std::uint32_t>(value);
  }
  if (const YAML::Node limit = planning["time_limit"]) {
    PICKPLACE_TRY(const double value, draft.ctx.number(limit, "planning.time_limit"));
    if (!(value > 0 && value <= 60)) {
      return draft.ctx.error(
          limit, "planning.time_limit",
          fmt::format("is the search time per move in (0, 60] s, got {:g}", value));
    }
    out.time_limit = value;
  }
  return {};
}

}  // namespace pickplace::task_reader
