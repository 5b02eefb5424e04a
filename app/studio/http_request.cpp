#include "studio/http_request.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>

// Only for its URL and query decoding (compiled in Debian's libcpp-httplib).
#include <httplib.h>

namespace pickplace::studio::http {
namespace {

bool isTokenChar(char c) {
  // RFC 9110 tchar.
  return std::isalnum(static_cast<unsigned char>(c)) != 0 ||
         std::string_view("!#$%&'*+-.^_`|~").find(c) != std::string_view::npos;
}

bool isToken(std::string_view text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), isTokenChar);
}

bool equalsIgnoreCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

std::string_view trimmedOws(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  return text;
}

/// Does the comma-separated list (a Connection header) hold `token`?
bool listHas(std::string_view list, std::string_view token) {
  while (!list.empty()) {
    const auto comma = list.find(',');
    if (equalsIgnoreCase(trimmedOws(list.substr(0, comma)), token)) return true;
    if (comma == std::string_view::npos) break;
    list.remove_prefix(comma + 1);
  }
  return false;
}

/// The next line of `buffer` from `at` without its CRLF/LF; npos when no line end is there.
std::size_t lineEnd(std::string_view buffer, std::size_t at) {
  return buffer.find('\n', at);
}

std::string_view lineAt(std::string_view buffer, std::size_t at, std::size_t end) {
  std::string_view line = buffer.substr(at, end - at);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

Refusal refuse(int status, std::string message) {
  return Refusal{status, std::move(message)};
}

std::variant<std::monostate, Refusal> readRequestLine(std::string_view line, Head& head) {
  // method SP request-target SP HTTP-version
  const auto first = line.find(' ');
  const auto second = first == std::string_view::npos ? first : line.find(' ', first + 1);
  if (second == std::string_view::npos || line.find(' ', second + 1) != std::string_view::npos) {
    return refuse(400, "malformed request line (expected: METHOD /path HTTP/1.1)");
  }
  const std::string_view method = line.substr(0, first);
  const std::string_view target = line.substr(first + 1, second - first - 1);
  const std::string_view version = line.substr(second + 1);
  if (!isToken(method)) return refuse(400, "malformed request method");
  if (version == "HTTP/1.1") {
    head.minor_version = 1;
  } else if (version == "HTTP/1.0") {
    head.minor_version = 0;
  } else if (version.starts_with("HTTP/")) {
    return refuse(505, "only HTTP/1.0 and HTTP/1.1 are served");
  } else {
    return refuse(400, "malformed HTTP version");
  }
  if (target.empty() || target.front() != '/') {
    return refuse(400, "the request target must be a path starting with '/'");
  }
  for (const char c : target) {
    if (static_cast<unsigned char>(c) <= 0x20 || c == 0x7f) {
      return refuse(400, "control characters in the request target");
    }
  }
  head.method = std::string(method);
  const auto question = target.find('?');
  head.path = httplib::detail::decode_url(std::string(target.substr(0, question)), false);
  if (question != std::string_view::npos) {
    httplib::Params params;
    httplib::detail::parse_query_text(std::string(target.substr(question + 1)), params);
    head.query.insert(params.begin(), params.end());
  }
  return std::monostate{};
}

}  // namespace

ParseResult parseHead(std::string_view buffer, std::size_t max_body) {
  // Empty lines before the request line are skipped (a client's CRLF after a body).
  std::size_t at = 0;
  while (at < buffer.size() && (buffer[at] == '\r' || buffer[at] == '\n')) ++at;
  if (at > kMaxRequestLine) return refuse(400, "too many empty lines before the request");

  const std::size_t request_end = lineEnd(buffer, at);
  if (request_end == std::string_view::npos) {
    if (buffer.size() - at > kMaxRequestLine) {
      return refuse(414, fmt::format("request line over {} bytes", kMaxRequestLine));
    }
    return Incomplete{};
  }
  if (request_end - at > kMaxRequestLine) {
    return refuse(414, fmt::format("request line over {} bytes", kMaxRequestLine));
  }
  Head head;
  if (auto bad = readRequestLine(lineAt(buffer, at, request_end), head);
      std::holds_alternative<Refusal>(bad)) {
    return std::get<Refusal>(std::move(bad));
  }
  head.keep_alive = head.minor_version == 1;

  bool has_length = false;
  bool close = false;
  bool keep_alive = false;
  std::size_t fields = 0;
  std::size_t line_start = request_end + 1;
  for (;;) {
    const std::size_t end = lineEnd(buffer, line_start);
    if (end == std::string_view::npos) {
      if (buffer.size() > kMaxHead) {
        return refuse(431, fmt::format("request head over {} bytes", kMaxHead));
      }
      return Incomplete{};
    }
    if (end + 1 > kMaxHead) return refuse(431, fmt::format("request head over {} bytes", kMaxHead));
    const std::string_view line = lineAt(buffer, line_start, end);
    line_start = end + 1;
    if (line.empty()) break;
    if (++fields > kMaxFields) {
      return refuse(431, fmt::format("more than {} header fields", kMaxFields));
    }
    if (line.front() == ' ' || line.front() == '\t') {
      return refuse(400, "folded header lines are not accepted");
    }
    const auto colon = line.find(':');
    if (colon == std::string_view::npos || !isToken(line.substr(0, colon))) {
      return refuse(400, "malformed header field (expected Name: value)");
    }
    const std::string_view name = line.substr(0, colon);
    const std::string_view value = trimmedOws(line.substr(colon + 1));
    for (const char c : value) {
      if ((static_cast<unsigned char>(c) < 0x20 && c != '\t') || c == 0x7f) {
        return refuse(400, "control characters in a header field");
      }
    }
    if (equalsIgnoreCase(name, "Content-Length")) {
      std::size_t length = 0;
      const char* begin = value.data();
      const char* value_end = value.data() + value.size();
      if (value.empty() || !std::all_of(value.begin(), value.end(), [](char c) {
            return std::isdigit(static_cast<unsigned char>(c)) != 0;
          })) {
        return refuse(
            400, fmt::format("Content-Length '{}' is not a count of bytes", value.substr(0, 40)));
      }
      const auto [ptr, ec] = std::from_chars(begin, value_end, length);
      if (ec == std::errc::result_out_of_range || (ec == std::errc() && length > max_body)) {
        return refuse(413, fmt::format("request body of {} bytes is over the limit of {} bytes",
                                       value.substr(0, 40), max_body));
      }
      if (ec != std::errc() || ptr != value_end) {
        return refuse(400, "Content-Length is not a count of bytes");
      }
      if (has_length && length != head.content_length) {
        return refuse(400, "two different Content-Length fields");
      }
      has_length = true;
      head.content_length = length;
    } else if (equalsIgnoreCase(name, "Transfer-Encoding")) {
      return refuse(501, "Transfer-Encoding is not supported: send a Content-Length");
    } else if (equalsIgnoreCase(name, "Connection")) {
      close = close || listHas(value, "close");
      keep_alive = keep_alive || listHas(value, "keep-alive");
    } else if (equalsIgnoreCase(name, "Expect")) {
      if (!equalsIgnoreCase(value, "100-continue")) {
        return refuse(417, fmt::format("Expect '{}' is not supported", value.substr(0, 40)));
      }
      head.expect_continue = true;
    } else if (equalsIgnoreCase(name, "Content-Type")) {
      head.content_type = std::string(value);
    }
  }
  if (close) {
    head.keep_alive = false;
  } else if (keep_alive) {
    head.keep_alive = true;
  }
  head.head_bytes = line_start;
  return head;
}

std::string_view reasonPhrase(int status) {
  switch (status) {
    case 100:
      return "Continue";
    case 200:
      return "OK";
    case 400:
      return "Bad Request";
    case 404:
      return "Not Found";
    case 405:
      return "Method Not Allowed";
    case 408:
      return "Request Timeout";
    case 413:
      return "Content Too Large";
    case 414:
      return "URI Too Long";
    case 415:
      return "Unsupported Media Type";
    case 417:
      return "Expectation Failed";
    case 422:
      return "Unprocessable Content";
    case 431:
      return "Request Header Fields Too Large";
    case 500:
      return "Internal Server Error";
    case 501:
      return "Not Implemented";
    case 503:
      return "Service Unavailable";
    case 505:
      return "HTTP Version Not Supported";
    default:
      return "Status";
  }
}

}  // namespace pickplace::studio::http
