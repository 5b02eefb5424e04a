#include "formats/yaml_util.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <yaml-cpp/depthguard.h>

#include "pickplace/core/text.hpp"
#include "pickplace/formats/document_limits.hpp"

namespace pickplace::yaml {

std::string Context::where(const YAML::Mark& mark, std::string_view field) const {
  std::string out = source_;
  if (!mark.is_null()) out += fmt::format(":{}:{}", mark.line + 1, mark.column + 1);
  if (!field.empty()) out += fmt::format(": {}", quoteInput(field, 2 * kMaxQuotedChars));
  return out;
}

std::string Context::where(const YAML::Node& node, std::string_view field) const {
  return where(node ? node.Mark() : YAML::Mark::null_mark(), field);
}

ErrorLocation Context::location(const YAML::Mark& mark, std::string_view field) const {
  ErrorLocation location;
  location.file = source_;
  if (!mark.is_null()) {
    location.line = mark.line + 1;
    location.column = mark.column + 1;
  }
  location.field = std::string(field);
  return location;
}

tl::unexpected<Error> Context::error(const YAML::Mark& mark, std::string_view field,
                                     std::string_view reason) const {
  return fail(ErrorKind::BadInput, fmt::format("{}: {}", where(mark, field), reason),
              location(mark, field));
}

tl::unexpected<Error> Context::error(const YAML::Node& node, std::string_view field,
                                     std::string_view reason) const {
  return error(node ? node.Mark() : YAML::Mark::null_mark(), field, reason);
}

Result<void> Context::requireMap(const YAML::Node& node, std::string_view field) const {
  if (!node.IsMap()) return error(node, field, "expected a mapping (key: value)");
  return {};
}

Result<void> Context::requireSequence(const YAML::Node& node, std::string_view field) const {
  if (!node.IsSequence()) return error(node, field, "expected a list");
  return {};
}

Result<YAML::Node> Context::require(const YAML::Node& map, std::string_view key,
                                    std::string_view field) const {
  const YAML::Node value = map[std::string(key)];
  if (!value) return error(map, field, "missing");
  return value;
}

Result<void> Context::checkKeys(const YAML::Node& map, std::string_view field,
                                std::span<const std::string_view> allowed) const {
  if (auto ok = requireMap(map, field); !ok) return ok;
  for (const auto& item : map) {
    const std::string key = item.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string reason = fmt::format("unknown key '{}'", quoteInput(key));
    if (const std::string near = suggest(key, allowed); !near.empty()) {
      reason += fmt::format(" (did you mean '{}'?)", near);
    } else {
      std::vector<std::string> names(allowed.begin(), allowed.end());
      reason += fmt::format(" (expected one of: {})", fmt::join(names, ", "));
    }
    return error(item.first, child(field, key), reason);
  }
  return {};
}

Result<double> Context::number(const YAML::Node& node, std::string_view field) const {
  if (!node) return error(YAML::Mark::null_mark(), field, "missing");
  if (!node.IsScalar()) return error(node, field, "expected a number");
  const std::string& text = node.Scalar();
  double value = 0;
  try {
    size_t used = 0;
    value = std::stod(text, &used);
    if (used != text.size()) throw std::invalid_argument(text);
  } catch (const std::exception&) {
    return error(node, field, fmt::format("expected a number, got '{}'", quoteInput(text)));
  }
  if (!std::isfinite(value)) {
    return error(node, field, fmt::format("'{}' is not finite", quoteInput(text)));
  }
  return value;
}

Result<std::string> Context::string(const YAML::Node& node, std::string_view field) const {
  if (!node) return error(YAML::Mark::null_mark(), field, "missing");
  if (!node.IsScalar()) return error(node, field, "expected a text value");
  return node.Scalar();
}

Result<bool> Context::boolean(const YAML::Node& node, std::string_view field) const {
  if (!node) return error(YAML::Mark::null_mark(), field, "missing");
  bool value = false;
  if (!node.IsScalar() || !YAML::convert<bool>::decode(node, value)) {
    return error(node, field, "expected true or false");
  }
  return value;
}

Result<std::vector<double>> Context::numbers(const YAML::Node& node, std::string_view field,
                                             int size) const {
  if (!node) return error(YAML::Mark::null_mark(), field, "missing");
  if (!node.IsSequence()) {
    return error(
        node, field,
        size >= 0 ? fmt::format("expected a list of {} numbers", size) : "expected a list");
  }
  if (size >= 0 && node.size() != static_cast<size_t>(size)) {
    return error(node, field, fmt::format("expected {} numbers, got {}", size, node.size()));
  }
  std::vector<double> out;
  for (size_t i = 0; i < node.size(); ++i) {
    PICKPLACE_TRY(const double value, number(node[i], child(field, i)));
    out.push_back(value);
  }
  return out;
}

namespace {

/// Where a node is in the document ("tasks[0].pick"), kept as links to the parents and written
/// out only for a message.
struct PathPart {
  const PathPart* parent = nullptr;
  std::string_view key;
  std::size_t index = 0;
  bool is_index = false;
};

std::string render(const PathPart* part) {
  if (part == nullptr) return "";
  const std::string before = render(part->parent);
  return part->is_index ? child(before, part->index) : child(before, part->key);
}

/// The checks every document passes before a reader sees it: no key twice in one mapping, keys
/// are names, and the limits of document_limits.hpp (depth; values with aliases expanded, so
/// the walk itself stops an alias bomb after kMaxDocumentNodes steps).
class ShapeCheck {
 public:
  explicit ShapeCheck(const Context& context) : context_(context) {}

  Result<void> walk(const YAML::Node& node, std::size_t depth, const PathPart* path) {
    if (++nodes_ > kMaxDocumentNodes) {
      return fail(ErrorKind::Limit,
                  fmt::format("{}: more than {} values (aliases counted each time they are used)",
                              context_.where(node.Mark(), render(path)), kMaxDocumentNodes),
                  context_.location(node.Mark(), render(path)));
    }
    if (!node.IsMap() && !node.IsSequence()) return {};
    if (depth > kMaxDocumentDepth) return tooDeep(node.Mark(), path);
    if (node.IsSequence()) {
      std::size_t index = 0;
      for (const auto& item : node) {
        const PathPart part{path, {}, index++, true};
        PICKPLACE_CHECK(walk(item, depth + 1, &part));
      }
      return {};
    }
    std::vector<std::pair<std::string_view, YAML::Mark>> keys;
    keys.reserve(node.size());
    for (const auto& item : node) {
      const PathPart part{path, item.first.Scalar(), 0, false};
      if (item.first.IsMap() || item.first.IsSequence()) {
        return context_.error(item.first, render(path),
                              "a key must be a name, not a mapping or list");
      }
      keys.emplace_back(item.first.Scalar(), item.first.Mark());
      PICKPLACE_CHECK(walk(item.second, depth + 1, &part));
    }
    // By name, then by place: a repeated key comes right after its first use. (std::sort, not
    // stable_sort: no temporary buffer from operator new(nothrow).)
    std::sort(keys.begin(), keys.end(), [](const auto& a, const auto& b) {
      return a.first != b.first ? a.first < b.first : a.second.pos < b.second.pos;
    });
    for (std::size_t i = 1; i < keys.size(); ++i) {
      if (keys[i].first != keys[i - 1].first) continue;
      const YAML::Mark& first = keys[i - 1].second;
      const YAML::Mark& second = keys[i].second;
      const PathPart part{path, keys[i].first, 0, false};
      return context_.error(
          second, render(&part),
          first.is_null()
              ? std::string("the key is given twice")
              : fmt::format("the key is given twice (first at line {})", first.line + 1));
    }
    return {};
  }

  tl::unexpected<Error> tooDeep(const YAML::Mark& mark, const PathPart* path) const {
    return fail(ErrorKind::Limit,
                fmt::format("{}: nested more than {} levels deep",
                            context_.where(mark, render(path)), kMaxDocumentDepth),
                context_.location(mark, render(path)));
  }

 private:
  const Context& context_;
  std::size_t nodes_ = 0;
};

}  // namespace

Result<YAML::Node> parse(std::string_view text, const Context& context) {
  // Every name and text value is UTF-8 (the JSON outputs carry them): refused here, at its
  // line and column, rather than passed on.
  if (const auto bad = firstInvalidUtf8(text)) {
    const TextPosition at = textPosition(text, *bad);
    YAML::Mark mark;
    mark.pos = static_cast<int>(*bad);
    mark.line = at.line - 1;
    mark.column = at.column - 1;
    return context.error(mark, "",
                         fmt::format("not UTF-8 text (byte 0x{:02X}): save the file as UTF-8",
                                     static_cast<unsigned char>(text[*bad])));
  }
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::DeepRecursion& e) {
    return ShapeCheck(context).tooDeep(e.mark, nullptr);
  } catch (const YAML::Exception& e) {
    return context.error(e.mark, "", e.msg);
  }
  ShapeCheck check(context);
  PICKPLACE_CHECK(check.walk(root, 1, nullptr));
  return root;
}

namespace {
size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}
}  // namespace

std::string suggest(std::string_view word, std::span<const std::string_view> candidates) {
  std::string best;
  size_t best_distance = std::numeric_limits<size_t>::max();
  for (auto candidate : candidates) {
    const size_t d = editDistance(word, candidate);
    if (d < best_distance) {
      best_distance = d;
      best = candidate;
    }
  }
  return best_distance <= std::max<size_t>(2, word.size() / 3) ? best : std::string();
}

std::string suggest(std::string_view word, const std::vector<std::string>& candidates) {
  const std::vector<std::string_view> views(candidates.begin(), candidates.end());
  return suggest(word, std::span<const std::string_view>(views));
}

std::string didYouMean(std::string_view word, const std::vector<std::string>& candidates) {
  const std::string near = suggest(word, candidates);
  return near.empty() ? std::string() : fmt::format(" (did you mean '{}'?)", near);
}

std::string child(std::string_view field, std::string_view key) {
  return field.empty() ? std::string(key) : fmt::format("{}.{}", field, key);
}

std::string child(std::string_view field, size_t index) {
  return fmt::format("{}[{}]", field, index);
}

}  // namespace pickplace::yaml
