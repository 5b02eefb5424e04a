#pragma once
// Text from outside (files, flags, stdin lines) as messages may show it: checked for UTF-8 and
// quoted short and escaped, so an error never floods the terminal or passes control bytes on.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace pickplace {

/// How much of an input a message echoes [characters]; longer text is cut with "...".
inline constexpr std::size_t kMaxQuotedChars = 80;

/// Where the first byte that is not part of valid UTF-8 is (0-based byte offset), or nullopt
/// when all of `text` is valid UTF-8 (overlong forms and surrogates are invalid).
std::optional<std::size_t> firstInvalidUtf8(std::string_view text);

/// 1-based line and column (in characters of the valid text before it) of a byte offset.
struct TextPosition {
  int line = 1;
  int column = 1;
};
TextPosition textPosition(std::string_view text, std::size_t offset);

/// `text` for a message: at most kMaxQuotedChars characters (then "..." and the total length),
/// control bytes and bytes that are not UTF-8 as \n, \t, \xNN; no quotes added.
std::string quoteInput(std::string_view text, std::size_t max_chars = kMaxQuotedChars);

/// Escapes &, <, >, " and ' for text nodes and attribute values.
std::string escapeXml(std::string_view text);

}  // namespace pickplace
