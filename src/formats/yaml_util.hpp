#pragma once
// Reading YAML with messages that name the file, line, column and field. Private to src/formats.
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "pickplace/core/error.hpp"
#include "pickplace/core/types.hpp"

namespace pickplace::yaml {

/// Where a node is, for messages: "file:line:col: field".
class Context {
 public:
  explicit Context(std::string source) : source_(std::move(source)) {}
  const std::string& source() const { return source_; }

  std::string where(const YAML::Node& node, std::string_view field) const;
  std::string where(const YAML::Mark& mark, std::string_view field) const;
  /// The same place as fields of an error.
  ErrorLocation location(const YAML::Mark& mark, std::string_view field) const;
  /// A bad-input error "file:line:col: field: reason" with its location filled in.
  tl::unexpected<Error> error(const YAML::Node& node, std::string_view field,
                              std::string_view reason) const;
  tl::unexpected<Error> error(const YAML::Mark& mark, std::string_view field,
                              std::string_view reason) const;

  /// Refuses keys outside `allowed`, suggesting the nearest allowed key for a misspelling.
  Result<void> checkKeys(const YAML::Node& map, std::string_view field,
                         std::span<const std::string_view> allowed) const;
  Result<void> checkKeys(const YAML::Node& map, std::string_view field,
                         std::initializer_list<std::string_view> allowed) const {
    return checkKeys(map, field, std::span(allowed.begin(), allowed.size()));
  }
  /// map[key], or a "missing" error at the map (its line) when the key is absent.
  Result<YAML::Node> require(const YAML::Node& map, std::string_view key,
                             std::string_view field) const;
  Result<void> requireMap(const YAML::Node& node, std::string_view field) const;
  Result<void> requireSequence(const YAML::Node& node, std::string_view field) const;

  Result<double> number(const YAML::Node& node, std::string_view field) const;
  Result<std::string> string(const YAML::Node& node, std::string_view field) const;
  Result<bool> boolean(const YAML::Node& node, std::string_view field) const;
  /// A sequence of exactly `size` numbers (any size when size < 0).
  Result<std::vector<double>> numbers(const YAML::Node& node, std::string_view field,
                                      int size) const;

 private:
  std::string source_;
};

/// Parses YAML text; a syntax error comes back with its line and column.
Result<YAML::Node> parse(std::string_view text, const Context& context);

/// Nearest candidate within a small edit distance, or empty.
std::string suggest(std::string_view word, std::span<const std::string_view> candidates);
inline std::string suggest(std::string_view word,
                           std::initializer_list<std::string_view> candidates) {
  return suggest(word, std::span(candidates.begin(), candidates.size()));
}
std::string suggest(std::string_view word, const std::vector<std::string>& candidates);
/// " (did you mean 'x'?)" for the nearest candidate, or "".
std::string didYouMean(std::string_view word, const std::vector<std::string>& candidates);

/// "field.sub" or "field[3]" paths for messages.
std::string child(std::string_view field, std::string_view key);
std::string child(std::string_view field, size_t index);

}  // namespace pickplace::yaml
