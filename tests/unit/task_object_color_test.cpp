// An object's optional `color:` (how the studio draws it): "#rrggbb", "#rgb" or a colour name;
// anything else is refused at its line.
#include <gtest/gtest.h>

#include <string>

#include "pickplace/formats/task_file.hpp"

namespace pickplace {
namespace {

std::string withColor(const std::string& color) {
  return "objects:\n  - name: cube\n    size: [20, 20, 20]\n    at: {xyz: [170, 0, 0]}\n"
         "    color: " +
         color + "\ntasks:\n  - pick: cube\n    place: {xyz: [0, 170, 0]}\n";
}

TEST(TaskObjectColor, HexAndNamesRead) {
  for (const std::string color : {"\"#ff8800\"", "\"#f80\"", "orange"}) {
    auto file = parseTaskYaml(withColor(color), "t.yaml");
    EXPECT_TRUE(file.has_value()) << color << ": " << file.error().message;
  }
}

TEST(TaskObjectColor, AnythingElseIsRefusedAtItsLine) {
  for (const std::string color : {"\"#ff88\"", "\"red!\"", "12"}) {
    auto file = parseTaskYaml(withColor(color), "t.yaml");
    ASSERT_FALSE(file.has_value()) << color;
    EXPECT_NE(file.error().message.find("t.yaml:5:12: objects[0].color"), std::string::npos)
        << file.error().message;
  }
}

}  // namespace
}  // namespace pickplace
