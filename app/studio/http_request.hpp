#pragma once
// The head of an HTTP/1.x request (request line and header fields) read from the bytes a
// connection has received so far: the server's front (server.cpp) calls it after every read.
// Pure functions, no sockets, so that the route tests and the fuzzer drive them directly.
//
// What it refuses, with the status the server answers before reading any body:
//   400 a malformed request line or header field, a bad or repeated Content-Length
//   413 a Content-Length over the body limit (or one that overflows)
//   414 a request line over kMaxRequestLine bytes; 431 a head over kMaxHead bytes
//   501 Transfer-Encoding (no chunked bodies: browsers send a length); 505 not HTTP/1.0 or 1.1
#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <variant>

namespace pickplace::studio::http {

inline constexpr std::size_t kMaxRequestLine = 8192;  ///< bytes, CRLF included
inline constexpr std::size_t kMaxHead = 16384;        ///< request line and fields [bytes]
inline constexpr std::size_t kMaxFields = 100;        ///< header fields in one request

struct Head {
  std::string method;
  std::string path;                               ///< percent-decoded, without the query
  std::multimap<std::string, std::string> query;  ///< decoded
  int minor_version = 1;                          ///< HTTP/1.<minor>
  std::size_t content_length = 0;                 ///< bytes of body that follow
  std::string content_type;
  bool keep_alive = true;        ///< HTTP/1.1 unless "Connection: close"; 1.0 only if asked
  bool expect_continue = false;  ///< "Expect: 100-continue"
  std::size_t head_bytes = 0;    ///< bytes of the buffer the head took, blank line included
};

/// The head is not complete yet: read more.
struct Incomplete {};

/// The request cannot be served: answer `status` with `message` and close the connection.
struct Refusal {
  int status = 400;
  std::string message;
};

using ParseResult = std::variant<Incomplete, Head, Refusal>;

/// Reads the head at the start of `buffer` (lines end in CRLF or LF; empty lines before the
/// request line are skipped, as RFC 9112 allows). `max_body` is the largest Content-Length
/// accepted.
ParseResult parseHead(std::string_view buffer, std::size_t max_body);

/// The reason phrase of a status code ("Not Found").
std::string_view reasonPhrase(int status);

}  // namespace pickplace::studio::http
