#pragma once
// YAML text <-> JSON documents, structure only (no schema): the studio's form edits a task file
// as JSON and saves it as YAML. Comments do not survive the round trip.
#include <nlohmann/json.hpp>
#include <string>

#include "pickplace/core/error.hpp"

namespace pickplace::studio {

/// YAML text -> JSON, keys in the order written. Plain scalars become numbers, booleans or null
/// where they read as such; quoted scalars stay strings. `source` names the text in messages
/// ("file:line:col: ...").
Result<nlohmann::ordered_json> yamlToJson(const std::string& text, const std::string& source);

/// JSON -> YAML text in the task files' style: block mappings, flow style for short lists of
/// numbers and small mappings such as {xyz: [170, 0, 0], rpy: [180, 0, 0]}.
std::string jsonToYaml(const nlohmann::ordered_json& document);

}  // namespace pickplace::studio
