// One `fk --batch` or `ik --batch` line on any bytes: the first byte picks the command and its
// flags (fk or ik, --deg, --mm, --all, the robot), the rest is the line. Every answer is one
// line of valid JSON; an error answer names the line. Never a crash, a throw or a hang.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string_view>

#include "cli/batch_lines.hpp"
#include "pickplace/formats/robot_file.hpp"

namespace {

const pickplace::RobotModel& robot(int which) {
  static const pickplace::RobotModel seed6r = *pickplace::loadRobot("seed6r");
  static const pickplace::RobotModel ur5 = *pickplace::loadRobot("ur5");
  return which == 0 ? seed6r : ur5;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t flags = data[0];
  const std::string_view line(reinterpret_cast<const char*>(data + 1), size - 1);
  const pickplace::RobotModel& model = robot((flags >> 4) & 1);
  pickplace::cli::BatchAnswer answer;
  if (flags & 1) {
    static const pickplace::IkSolver seed6r_ik(robot(0));
    static const pickplace::IkSolver ur5_ik(robot(1));
    pickplace::cli::IkBatchOptions options;
    options.mm = (flags & 2) != 0;
    options.all = (flags & 4) != 0;
    options.reference = model.home();
    answer = pickplace::cli::ikBatchLine((flags >> 4) & 1 ? ur5_ik : seed6r_ik, line, 7, options);
  } else {
    pickplace::cli::FkBatchOptions options;
    options.deg = (flags & 2) != 0;
    options.mm = (flags & 4) != 0;
    options.frames = (flags & 8) != 0;
    answer = pickplace::cli::fkBatchLine(model, line, 7, options);
  }
  if (answer.json.empty()) return 0;  // a blank line
  if (answer.json.find('\n') != std::string::npos) __builtin_trap();
  const nlohmann::json j = nlohmann::json::parse(answer.json, nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.value("line", 0) != 7) __builtin_trap();
  if (answer.bad_input && !j.contains("error")) __builtin_trap();
  return 0;
}
