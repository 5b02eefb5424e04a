#include "pickplace/formats/yaml_json.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>

#include "formats/yaml_util.hpp"

namespace pickplace {
namespace {

nlohmann::ordered_json scalarJson(const YAML::Node& node) {
  const std::string& text = node.Scalar();
  // "!" is the tag of a quoted (non-plain) scalar: always a string.
  if (node.Tag() == "!") return text;
  if (text.empty() || text == "~" || text == "null" || text == "Null" || text == "NULL") {
    return nullptr;
  }
  if (text == "true" || text == "True" || text == "TRUE") return true;
  if (text == "false" || text == "False" || text == "FALSE") return false;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (*begin == '+') ++begin;
  long long integer = 0;
  auto [int_end, int_ec] = std::from_chars(begin, end, integer);
  if (int_ec == std::errc() && int_end == end) return integer;
  double real = 0;
  auto [real_end, real_ec] = std::from_chars(begin, end, real);
  if (real_ec == std::errc() && real_end == end && std::isfinite(real)) return real;
  return text;
}

nlohmann::ordered_json nodeJson(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return nullptr;
    case YAML::NodeType::Scalar:
      return scalarJson(node);
    case YAML::NodeType::Sequence: {
      nlohmann::ordered_json out = nlohmann::ordered_json::array();
      for (const auto& item : node) out.push_back(nodeJson(item));
      return out;
    }
    case YAML::NodeType::Map: {
      nlohmann::ordered_json out = nlohmann::ordered_json::object();
      for (const auto& item : node) out[item.first.Scalar()] = nodeJson(item.second);
      return out;
    }
  }
  return nullptr;
}

bool isScalar(const nlohmann::ordered_json& j) {
  return !j.is_object() && !j.is_array();
}

}  // namespace

/// Short lists of scalars and small mappings of those go on one line.
bool yamlFlowStyle(const nlohmann::ordered_json& j) {
  if (isScalar(j)) return true;
  if (j.is_array()) {
    if (j.size() > 8) return false;
    for (const auto& item : j) {
      if (!isScalar(item)) return false;
    }
    return true;
  }
  if (j.size() > 4) return false;
  for (const auto& [key, value] : j.items()) {
    if (!isScalar(value) && !(value.is_array() && yamlFlowStyle(value))) return false;
  }
  return true;
}

namespace {

void emit(YAML::Emitter& out, const nlohmann::ordered_json& j) {
  if (j.is_null()) {
    out << YAML::Null;
  } else if (j.is_boolean()) {
    out << j.get<bool>();
  } else if (j.is_number_integer()) {
    out << j.get<long long>();
  } else if (j.is_number_unsigned()) {
    out << j.get<unsigned long long>();
  } else if (j.is_number_float()) {
    // Shortest text that reads back as the same double; integral values without ".0".
    const double v = j.get<double>();
    out << fmt::format("{}", v);
  } else if (j.is_string()) {
    // A string that would read back as a number, boolean or null is quoted.
    const std::string text = j.get<std::string>();
    YAML::Node plain(text);
    if (!scalarJson(plain).is_string() || text.empty()) {
      out << YAML::DoubleQuoted << text;
    } else {
      out << text;
    }
  } else if (j.is_array()) {
    out << (yamlFlowStyle(j) ? YAML::Flow : YAML::Block) << YAML::BeginSeq;
    for (const auto& item : j) emit(out, item);
    out << YAML::EndSeq;
  } else {
    out << (yamlFlowStyle(j) ? YAML::Flow : YAML::Block) << YAML::BeginMap;
    for (const auto& [key, value] : j.items()) {
      out << YAML::Key << key << YAML::Value;
      emit(out, value);
    }
    out << YAML::EndMap;
  }
}

/// Every collection in flow style: the value on one line.
void emitFlow(YAML::Emitter& out, const nlohmann::ordered_json& j) {
  if (j.is_array()) {
    out << YAML::Flow << YAML::BeginSeq;
    for (const auto& item : j) emitFlow(out, item);
    out << YAML::EndSeq;
  } else if (j.is_object()) {
    out << YAML::Flow << YAML::BeginMap;
    for (const auto& [key, value] : j.items()) {
      out << YAML::Key << key << YAML::Value;
      emitFlow(out, value);
    }
    out << YAML::EndMap;
  } else {
    emit(out, j);
  }
}

}  // namespace

std::string jsonToYamlFlow(const nlohmann::ordered_json& value) {
  YAML::Emitter out;
  emitFlow(out, value);
  return out.c_str();
}

Result<nlohmann::ordered_json> yamlToJson(std::string_view text, const std::string& source) {
  const yaml::Context context(source);
  auto root = yaml::parse(text, context);
  if (!root) return tl::unexpected(root.error());
  return nodeJson(*root);
}

std::string jsonToYaml(const nlohmann::ordered_json& document) {
  YAML::Emitter out;
  out.SetIndent(2);
  if (document.is_object()) {
    out << YAML::BeginMap;
    for (const auto& [key, value] : document.items()) {
      out << YAML::Key << key << YAML::Value;
      emit(out, value);
    }
    out << YAML::EndMap;
  } else {
    emit(out, document);
  }
  std::string text = out.c_str();
  if (!text.empty() && text.back() != '\n') text += '\n';
  return text;
}

}  // namespace pickplace
