// The URDF reader on any bytes: a model or an error, never a crash. The source names a folder
// that does not exist, so no mesh named by the input resolves against a real one.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "pickplace/formats/urdf_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto robot = pickplace::parseUrdf(text, "/nonexistent-fuzz/fuzz.urdf");
  if (!robot && robot.error().message.empty()) __builtin_trap();
  return 0;
}
