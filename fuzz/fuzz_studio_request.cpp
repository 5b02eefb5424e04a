// Studio::handle on any request body: the first byte picks the route, the rest is the body. An
// answer with a status and a JSON (or CSV) body, never a crash or an exception; never a 500.
// The routes that only read the body (task/parse goes through the same readTaskBody as plan,
// plan/csv and simulate); with PICKPLACE_FUZZ_PLAN=1 (make test-deep) the planning routes too,
// ~100 times slower per input in this build.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "studio/studio.hpp"

namespace {

const pickplace::studio::Studio& studio() {
  static const pickplace::studio::Studio instance =
      *pickplace::studio::Studio::create(pickplace::studio::StudioConfig{});
  return instance;
}

constexpr const char* kRoutes[] = {"/api/task/parse", "/api/task/yaml", "/api/fk",      "/api/ik",
                                   "/api/plan",       "/api/plan/csv",  "/api/simulate"};
constexpr std::size_t kReadingRoutes = 4;

std::size_t routeCount() {
  static const bool plan = std::getenv("PICKPLACE_FUZZ_PLAN") != nullptr;
  return plan ? std::size(kRoutes) : kReadingRoutes;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  pickplace::studio::Request request;
  request.method = "POST";
  request.path = kRoutes[data[0] % routeCount()];
  request.body.assign(reinterpret_cast<const char*>(data) + 1, size - 1);
  const auto response = studio().handle(request);
  if (response.status == 500) __builtin_trap();  // an internal error is a bug
  if (response.content_type == "application/json" && !nlohmann::json::accept(response.body)) {
    __builtin_trap();
  }
  return 0;
}
