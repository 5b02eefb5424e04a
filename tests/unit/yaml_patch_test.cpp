// patchYaml: the user's text edited in place. Unchanged parts stay byte for byte (comments, key
// order, blank lines, spacing), edited values are written where they stood, and the result
// always reads back as the edited document.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "pickplace/formats/yaml_json.hpp"

namespace pickplace {
namespace {

using Json = nlohmann::ordered_json;

const std::string kTask = R"(# my cell: a comment at the top
robot: seed6r   # the report's arm
units: {length: mm, angle: deg}

objects:
  - name: cube        # 20 mm
    size: [20, 20, 20]
    at: {xyz: [170, 0, 0], rpy: [180, 0, 0]}
tasks:
  # the one task
  - pick: cube
    place: {xyz: [0, 170, 0], rpy: [180, 0, 0]}
    approach: 50
motion:
  joint:   {profile: lspb, speed: 0.5}
  linear:  {profile: lspb, speed: 100}
)";

Json read(const std::string& text) {
  return *yamlToJson(text, "t.yaml");
}

std::string patched(const std::string& text, const Json& edited) {
  auto out = patchYaml(text, edited, "t.yaml");
  EXPECT_TRUE(out.has_value());
  if (!out) return "";
  // Whatever the edit, the text reads back as the edited document.
  // (as unordered documents: numbers by value, mappings whatever their key order)
  EXPECT_EQ(nlohmann::json::parse(read(*out).dump()), nlohmann::json::parse(edited.dump())) << *out;
  return *out;
}

TEST(YamlPatch, AnUnchangedDocumentIsTheTextItself) {
  EXPECT_EQ(patched(kTask, read(kTask)), kTask);
  // Key order in the JSON does not matter: the file's order is kept.
  Json reordered = Json::object();
  const Json doc = read(kTask);
  for (auto it = doc.rbegin(); it != doc.rend(); ++it) reordered[it.key()] = it.value();
  EXPECT_EQ(patched(kTask, reordered), kTask);
}

TEST(YamlPatch, AChangedNumberChangesOnlyItsCharacters) {
  Json doc = read(kTask);
  doc["tasks"][0]["place"]["xyz"][0] = 13.5;
  std::string expected = kTask;
  expected.replace(expected.find("[0, 170, 0]"), 11, "[13.5, 170, 0]");
  EXPECT_EQ(patched(kTask, doc), expected);
}

TEST(YamlPatch, ScalarsKeepTheirTrailingComments) {
  Json doc = read(kTask);
  doc["robot"] = "puma560";
  doc["objects"][0]["name"] = "box";
  doc["tasks"][0]["pick"] = "box";
  const std::string out = patched(kTask, doc);
  EXPECT_NE(out.find("robot: puma560   # the report's arm\n"), std::string::npos) << out;
  EXPECT_NE(out.find("  - name: box        # 20 mm\n"), std::string::npos) << out;
  EXPECT_NE(out.find("  # the one task\n  - pick: box\n"), std::string::npos) << out;
}

TEST(YamlPatch, NewKeysAndItemsGoAtTheEndOfTheirBlockInItsIndentation) {
  Json doc = read(kTask);
  doc["tasks"][0]["retreat"] = 30;
  doc["objects"].push_back(Json{{"name", "peg"}, {"size", {10, 10, 40}}});
  doc["tool"] = Json{{"xyz", {0, 0, 60}}, {"rpy", {0, 0, 0}}};
  const std::string out = patched(kTask, doc);
  EXPECT_NE(out.find("    approach: 50\n    retreat: 30\n"), std::string::npos) << out;
  EXPECT_NE(out.find("    at: {xyz: [170, 0, 0], rpy: [180, 0, 0]}\n  - name: peg\n    size: [10, "
                     "10, 40]\n"),
            std::string::npos)
      << out;
  EXPECT_TRUE(out.starts_with("# my cell: a comment at the top\nrobot: seed6r   # the report's"));
  EXPECT_NE(out.find("\ntool: {xyz: [0, 0, 60], rpy: [0, 0, 0]}\n"), std::string::npos) << out;
}

TEST(YamlPatch, RemovedKeysAndItemsLeaveWithTheirLines) {
  Json doc = read(kTask);
  doc["tasks"][0].erase("approach");
  doc.erase("units");
  const std::string out = patched(kTask, doc);
  EXPECT_EQ(out.find("approach"), std::string::npos);
  EXPECT_EQ(out.find("units"), std::string::npos);
  EXPECT_NE(out.find("# the report's arm\n\nobjects:"), std::string::npos) << out;
}

TEST(YamlPatch, AValueThatChangesShapeIsWrittenInTheBlocksStyle) {
  Json doc = read(kTask);
  doc["motion"]["joint"] = 0.5;  // a mapping turned scalar
  doc["tasks"][0]["place"] = "drop";
  Json program = Json::array();
  program.push_back(Json{{"movej", "home"}});
  program.push_back(Json{{"movel", {{"xyz", {170, 0, 50}}, {"rpy", {180, 0, 0}}, {"frame", "w"}}}});
  program.push_back("grip");
  doc["program"] = program;
  const std::string out = patched(kTask, doc);
  EXPECT_NE(out.find("  joint:   0.5\n  linear:  {profile: lspb, speed: 100}\n"), std::string::npos)
      << out;
  EXPECT_NE(out.find("    place: drop\n"), std::string::npos) << out;
  EXPECT_NE(out.find("\nprogram:\n  - {movej: home}\n  - movel: {xyz: [170, 0, 50], "),
            std::string::npos)
      << out;
}

TEST(YamlPatch, RandomEditsAlwaysReadBackAsTheEditedDocument) {
  // Seeded: numbers changed, keys removed and added, items removed and appended, anywhere.
  std::mt19937 rng(16);
  for (int round = 0; round < 200; ++round) {
    Json doc = read(kTask);
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      switch (rng() % 6) {
        case 0:
          doc["tasks"][0]["place"]["xyz"][rng() % 3] = static_cast<double>(rng() % 1000) / 4;
          break;
        case 1:
          doc["objects"][0]["at"]["rpy"] = Json::array({1, 2, 3, 4, 5, 6, 7, 8, 9, 10});
          break;
        case 2:
          if (doc.contains("motion")) doc["motion"].erase("linear");
          break;
        case 3:
          doc["objects"].push_back(Json{{"name", fmt::format("o{}", rng() % 100)}});
          break;
        case 4:
          if (doc["objects"].size() > 1) doc["objects"].erase(doc["objects"].begin());
          break;
        default:
          doc["extra" + std::to_string(rng() % 3)] = Json{{"a", rng() % 10}, {"b", "x: y"}};
      }
    }
    patched(kTask, doc);
  }
}

TEST(YamlPatch, AnOriginalThatDoesNotParseIsAnErrorAtItsLine) {
  auto out = patchYaml("a: [1, 2\nb: 3\n", Json::object(), "broken.yaml");
  ASSERT_FALSE(out.has_value());
  EXPECT_NE(out.error().message.find("broken.yaml:"), std::string::npos) << out.error().message;
}

}  // namespace
}  // namespace pickplace
