#pragma once
// YAML text <-> JSON documents, structure only (no schema): the studio's form edits a task file
// as JSON and saves it as YAML. Comments do not survive the round trip.
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "pickplace/core/error.hpp"

namespace pickplace {

/// YAML text -> JSON, keys in the order written. Plain scalars become numbers, booleans or null
/// where they read as such; quoted scalars stay strings. `source` names the text in messages
/// ("file:line:col: ..."). Read as the task and robot readers read (yaml::parse): duplicate keys
/// are an error, and documents past document_limits.hpp are refused with ErrorKind::Limit.
Result<nlohmann::ordered_json> yamlToJson(std::string_view text, const std::string& source);

/// JSON -> YAML text in the task files' style: block mappings, flow style for short lists of
/// numbers and small mappings such as {xyz: [170, 0, 0], rpy: [180, 0, 0]}. Recursive: the
/// document must be within kMaxDocumentDepth (as yamlToJson's and the studio's request parser's
/// documents are).
std::string jsonToYaml(const nlohmann::ordered_json& document);

}  // namespace pickplace
