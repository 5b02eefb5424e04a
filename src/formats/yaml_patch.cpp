// patchYaml: the user's YAML text edited in place to read as the studio's edited document, so
// that saving keeps the comments, key order and formatting, and the planner's messages name the
// lines of the user's own file. The original's nodes (yaml-cpp marks: where each starts) are
// walked beside the edited JSON; only what differs is rewritten, as text edits on the original.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "formats/yaml_util.hpp"
#include "pickplace/formats/yaml_json.hpp"

namespace pickplace {
namespace {

using Json = nlohmann::ordered_json;

/// Equal as documents: mappings whatever their key order, numbers by value (170 == 170.0).
bool same(const Json& a, const Json& b) {
  if (a.is_number() && b.is_number()) return a.get<double>() == b.get<double>();
  if (a.type() != b.type()) return false;
  if (a.is_object()) {
    if (a.size() != b.size()) return false;
    for (const auto& [key, value] : a.items()) {
      const auto it = b.find(key);
      if (it == b.end() || !same(value, *it)) return false;
    }
    return true;
  }
  if (a.is_array()) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i) {
      if (!same(a[i], b[i])) return false;
    }
    return true;
  }
  return a == b;
}

/// Whether jsonToYaml writes the value on one line (it is written there in flow style).
bool flowable(const Json& j) {
  return yamlFlowStyle(j);
}

/// `text`'s lines indented by `indent` spaces, the first one too unless `skip_first`.
std::string indented(const std::string& text, size_t indent, bool skip_first) {
  std::string out;
  size_t start = 0;
  bool first = true;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    if (!(first && skip_first) && end > start) out.append(indent, ' ');
    out.append(text, start, end - start);
    out += '\n';
    start = end + 1;
    first = false;
  }
  return out;
}

/// A block of the edited document in the task files' style (jsonToYaml), without its last
/// newline.
std::string blockYaml(const Json& value) {
  std::string text = jsonToYaml(value);
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

/// Where a node starts in the text, and its column (yaml-cpp's marks are ints, never < 0 for a
/// node that was read).
size_t offsetOf(const YAML::Node& node) {
  return static_cast<size_t>(std::max(0, node.Mark().pos));
}
size_t columnOf(const YAML::Node& node) {
  return static_cast<size_t>(std::max(0, node.Mark().column));
}

struct Edit {
  size_t begin;
  size_t end;
  std::string text;
  size_t order;
};

class Patcher {
 public:
  explicit Patcher(std::string text) : text_(std::move(text)) {
    if (text_.empty() || text_.back() != '\n') text_ += '\n';
    starts_.push_back(0);
    for (size_t i = 0; i < text_.size(); ++i) {
      if (text_[i] == '\n' && i + 1 < text_.size()) starts_.push_back(i + 1);
    }
  }

  const std::string& text() const { return text_; }
  int lines() const { return static_cast<int>(starts_.size()); }

  /// Edits `node` (read as `was`) to read as `now`; `end_line`: the first line after the
  /// node's block (its next sibling's line, or its parent's end).
  bool patch(const YAML::Node& node, const Json& was, const Json& now, int end_line, bool in_flow) {
    if (same(was, now)) return true;
    const size_t at = offsetOf(node);
    const bool flow_collection = at < text_.size() && (text_[at] == '[' || text_[at] == '{');
    if (node.IsMap() && now.is_object() && !flow_collection) {
      return patchBlockMap(node, was, now, end_line);
    }
    if (node.IsSequence() && now.is_array() && !flow_collection) {
      return patchBlockSequence(node, was, now, end_line);
    }
    if (flow_collection && node.IsSequence() && now.is_array() && now.size() == was.size()) {
      for (size_t i = 0; i < was.size(); ++i) {
        if (!patch(node[i], was[i], now[i], end_line, true)) return false;
      }
      return true;
    }
    if (flow_collection && node.IsMap() && now.is_object() && sameKeys(was, now)) {
      for (const auto& item : node) {
        const std::string key = item.first.Scalar();
        if (!patch(item.second, was[key], now[key], end_line, true)) return false;
      }
      return true;
    }
    if (node.IsScalar() || flow_collection) {
      const size_t end = inlineEnd(at, in_flow);
      if (end == std::string::npos) return false;
      if (!flowable(now)) return false;  // a block where a value stood: the caller replaces
      add(at, end, jsonToYamlFlow(now));
      return true;
    }
    return false;
  }

  /// The value of `key` in a block mapping replaced as a whole (its text after "key:").
  bool replaceValue(const YAML::Node& key, const YAML::Node& value, const Json& now, int end_line) {
    const size_t colon = colonAfter(key);
    if (colon == std::string::npos) return false;
    const size_t from = colon + 1;
    size_t to = from;
    if (value.IsDefined() && !value.IsNull()) to = contentEnd(key.Mark().line, end_line);
    // Appended, not `" " + text`: GCC 12 at -O3 (make bench) warns a false -Wrestrict on the
    // insert at the front that operator+ does.
    std::string replacement = flowable(now) ? " " : "\n";
    if (flowable(now)) {
      replacement += jsonToYamlFlow(now);
    } else {
      replacement += indented(blockYaml(now), columnOf(key) + 2, false);
      if (replacement.back() == '\n') replacement.pop_back();
    }
    add(from, to, replacement);
    return true;
  }

  std::string apply() {
    std::stable_sort(edits_.begin(), edits_.end(), [](const Edit& a, const Edit& b) {
      return a.begin != b.begin ? a.begin > b.begin : a.order > b.order;
    });
    std::string out = text_;
    size_t limit = std::string::npos;  // edits must not overlap
    for (const Edit& e : edits_) {
      if (e.end > limit) return {};
      out.replace(e.begin, e.end - e.begin, e.text);
      limit = e.begin;
    }
    return out;
  }

 private:
  static bool sameKeys(const Json& a, const Json& b) {
    if (a.size() != b.size()) return false;
    for (const auto& [key, value] : a.items()) {
      if (!b.contains(key)) return false;
    }
    return true;
  }

  bool patchBlockMap(const YAML::Node& node, const Json& was, const Json& now, int end_line) {
    std::vector<std::pair<YAML::Node, YAML::Node>> items;
    for (const auto& item : node) items.emplace_back(item.first, item.second);
    for (size_t i = 0; i < items.size(); ++i) {
      const auto& [key, value] = items[i];
      const int next = i + 1 < items.size() ? items[i + 1].first.Mark().line : end_line;
      const std::string name = key.Scalar();
      if (!now.contains(name)) {
        deleteLines(key.Mark().line, next);
        continue;
      }
      if (same(was[name], now[name])) continue;
      const bool value_inline = value.IsScalar() || (value.IsDefined() && !value.IsNull() &&
                                                     value.Mark().line == key.Mark().line);
      if (value.IsNull() || (value_inline && !flowable(now[name])) ||
          (!value_inline && (value.IsMap() != now[name].is_object() ||
                             value.IsSequence() != now[name].is_array()))) {
        if (!replaceValue(key, value, now[name], next)) return false;
        continue;
      }
      if (!patch(value, was[name], now[name], next, false)) {
        if (!replaceValue(key, value, now[name], next)) return false;
      }
    }
    // New keys: after the mapping's last line, at its keys' column.
    const size_t column = columnOf(node);
    const size_t after = lineAfter(contentLine(node.Mark().line, end_line));
    for (const auto& [key, value] : now.items()) {
      if (was.contains(key)) continue;
      Json one = Json::object();
      one[key] = value;
      add(after, after, indented(blockYaml(one), column, false));
    }
    return true;
  }

  bool patchBlockSequence(const YAML::Node& node, const Json& was, const Json& now, int end_line) {
    std::vector<YAML::Node> items(node.begin(), node.end());
    for (size_t i = 0; i < items.size(); ++i) {
      const int line = itemLine(items[i]);
      const int next = i + 1 < items.size() ? itemLine(items[i + 1]) : end_line;
      if (i >= now.size()) {
        deleteLines(line, next);
        continue;
      }
      if (same(was[i], now[i])) continue;
      if (!patch(items[i], was[i], now[i], next, false)) {
        // The item as a whole, after its "- ".
        const size_t from = offsetOf(items[i]);
        const size_t to = lineEndOffset(contentLine(line, next));
        if (items[i].IsNull()) return false;
        add(from, to, indented(blockYaml(now[i]), columnOf(items[i]), true));
        trimLastNewline();
      }
    }
    const size_t dash = columnOf(node);
    const int last = items.empty() ? node.Mark().line : contentLine(node.Mark().line, end_line);
    const size_t after = lineAfter(last);
    for (size_t i = items.size(); i < now.size(); ++i) {
      add(after, after, indented("- " + indented(blockYaml(now[i]), 2, true), dash, false));
    }
    return true;
  }

  /// The line of a list item's "- " (the item's own line unless it starts on the next).
  int itemLine(const YAML::Node& item) const { return static_cast<int>(item.Mark().line); }

  void add(size_t begin, size_t end, std::string text) {
    edits_.push_back({begin, end, std::move(text), edits_.size()});
  }

  /// The last replacement's text without the newline indented() ends it with (an item replaced
  /// in place keeps the line's own newline).
  void trimLastNewline() {
    std::string& t = edits_.back().text;
    if (!t.empty() && t.back() == '\n') t.pop_back();
  }

  bool isContent(int line) const {
    const size_t begin = starts_[static_cast<size_t>(line)];
    const size_t end = lineEndOffset(line);
    for (size_t i = begin; i < end; ++i) {
      if (text_[i] == ' ' || text_[i] == '\t' || text_[i] == '\r') continue;
      return text_[i] != '#';
    }
    return false;
  }

  /// The last line with content (not blank, not only a comment) in [first, end_line).
  int contentLine(int first, int end_line) const {
    int last = first;
    for (int line = first; line < std::min(end_line, lines()); ++line) {
      if (isContent(line)) last = line;
    }
    return last;
  }

  size_t contentEnd(int first, int end_line) const {
    return lineEndOffset(contentLine(first, end_line));
  }

  size_t lineEndOffset(int line) const {
    const size_t end = text_.find('\n', starts_[static_cast<size_t>(line)]);
    return end == std::string::npos ? text_.size() : end;
  }

  size_t lineAfter(int line) const { return std::min(text_.size(), lineEndOffset(line) + 1); }

  /// Deletes the lines of a key or item: from `first` through its last content line.
  void deleteLines(int first, int end_line) {
    add(starts_[static_cast<size_t>(first)], lineAfter(contentLine(first, end_line)), "");
  }

  /// The ':' after a block mapping's key.
  size_t colonAfter(const YAML::Node& key) const {
    const size_t end = inlineEnd(offsetOf(key), true);
    if (end == std::string::npos) return end;
    const size_t colon = text_.find_first_not_of(" \t", end);
    return colon != std::string::npos && text_[colon] == ':' ? colon : std::string::npos;
  }

  /// Where the scalar or flow collection starting at `at` ends (one past its last character).
  size_t inlineEnd(size_t at, bool in_flow) const {
    const size_t n = text_.size();
    const char c = text_[at];
    if (c == '"' || c == '\'') return quotedEnd(at);
    if (c == '[' || c == '{') {
      int depth = 0;
      for (size_t i = at; i < n; ++i) {
        const char d = text_[i];
        if (d == '"' || d == '\'') {
          i = quotedEnd(i);
          if (i == std::string::npos) return i;
          --i;
        } else if (d == '[' || d == '{') {
          ++depth;
        } else if (d == ']' || d == '}') {
          if (--depth == 0) return i + 1;
        }
      }
      return std::string::npos;
    }
    size_t i = at;
    while (i < n && text_[i] != '\n') {
      const char d = text_[i];
      if (in_flow && (d == ',' || d == ']' || d == '}')) break;
      if (d == '#' && i > at && (text_[i - 1] == ' ' || text_[i - 1] == '\t')) break;
      if (d == ':' && (i + 1 == n || text_[i + 1] == ' ' || text_[i + 1] == '\n')) break;
      ++i;
    }
    while (i > at && (text_[i - 1] == ' ' || text_[i - 1] == '\t' || text_[i - 1] == '\r')) --i;
    return i;
  }

  size_t quotedEnd(size_t at) const {
    const char q = text_[at];
    for (size_t i = at + 1; i < text_.size(); ++i) {
      if (q == '"' && text_[i] == '\\') {
        ++i;
      } else if (text_[i] == q) {
        if (q == '\'' && i + 1 < text_.size() && text_[i + 1] == '\'') {
          ++i;
        } else {
          return i + 1;
        }
      }
    }
    return std::string::npos;
  }

  std::string text_;
  std::vector<size_t> starts_;
  std::vector<Edit> edits_;
};

}  // namespace

Result<std::string> patchYaml(std::string_view original, const nlohmann::ordered_json& edited,
                              const std::string& source) {
  const yaml::Context context(source);
  auto root = yaml::parse(original, context);
  if (!root) return tl::unexpected(root.error());
  auto was = yamlToJson(original, source);
  if (!was) return tl::unexpected(was.error());
  if (same(*was, edited)) return std::string(original);
  if (root->IsMap() && edited.is_object() && was->is_object()) {
    Patcher patcher{std::string(original)};
    if (patcher.patch(*root, *was, edited, patcher.lines(), false)) {
      std::string text = patcher.apply();
      auto back = text.empty() ? Result<nlohmann::ordered_json>(fail("overlapping edits"))
                               : yamlToJson(text, source);
      if (back && same(*back, edited)) return text;
    }
  }
  return jsonToYaml(edited);  // a form of YAML the patcher does not edit: written anew
}

}  // namespace pickplace
