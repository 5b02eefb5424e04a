// The task-file reader on any bytes: an answer (a task or an error), never a crash, a hang or
// unbounded memory. Robots: built-in names only, so no input makes the fuzzer open a file.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "pickplace/formats/robot_file.hpp"
#include "pickplace/formats/task_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  pickplace::TaskReadOptions options;
  options.robot_lookup = [](const std::string& name) -> pickplace::Result<pickplace::RobotModel> {
    for (const auto& builtin : pickplace::builtinRobotNames()) {
      if (builtin == name) return pickplace::loadRobot(name);
    }
    return pickplace::fail("not a built-in robot");
  };
  auto task = pickplace::parseTaskYaml(text, "fuzz.yaml", options);
  if (!task && task.error().message.empty()) __builtin_trap();  // every error says why
  return 0;
}
