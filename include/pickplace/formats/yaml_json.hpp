#pragma once
// YAML text <-> JSON documents, structure only (no schema): the studio's form edits a task file
// as JSON and saves it as YAML. jsonToYaml writes a new text (no comments); patchYaml edits the
// user's own text in place, so comments, key order, formatting and line numbers survive.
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

/// Whether jsonToYaml writes `value` on one line in flow style (a scalar, a short list of
/// scalars, a small mapping of those).
bool yamlFlowStyle(const nlohmann::ordered_json& value);

/// A scalar or a flow collection on one line ([170, 0, 0], {xyz: [1, 2, 3]}, "text").
std::string jsonToYamlFlow(const nlohmann::ordered_json& value);

/// The YAML text `original` edited to read as `edited`: every byte of `original` where the
/// document did not change (comments, key order, blank lines, quoting), a changed value written
/// over the old one's text, a new key or list item appended in its block's indentation, a
/// removed one deleted with its lines. A text that does not read back as `edited` (a YAML form
/// the editor does not know) falls back to jsonToYaml(edited). `source` names `original` in the
/// error of an original that does not parse.
Result<std::string> patchYaml(std::string_view original, const nlohmann::ordered_json& edited,
                              const std::string& source);

}  // namespace pickplace
