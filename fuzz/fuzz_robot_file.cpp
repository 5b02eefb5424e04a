// The robot-file reader on any bytes: a model or an error, never a crash.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "pickplace/formats/robot_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto robot = pickplace::parseRobotYaml(text, "fuzz.yaml");
  if (!robot && robot.error().message.empty()) __builtin_trap();
  return 0;
}
