// The HTTP head parser of the studio's front (http_request.hpp), on byte strings.
#include "studio/http_request.hpp"

#include <gtest/gtest.h>

#include <string>

namespace pickplace::studio::http {
namespace {

constexpr std::size_t kLimit = 4u << 20;

Head headOf(const std::string& bytes) {
  const auto result = parseHead(bytes, kLimit);
  EXPECT_TRUE(std::holds_alternative<Head>(result)) << bytes;
  return std::holds_alternative<Head>(result) ? std::get<Head>(result) : Head{};
}

int refusalOf(const std::string& bytes, std::size_t limit = kLimit) {
  const auto result = parseHead(bytes, limit);
  if (const auto* refusal = std::get_if<Refusal>(&result)) return refusal->status;
  return 0;
}

TEST(HttpHead, ReadsTheRequestLineFieldsAndWhereTheHeadEnds) {
  const std::string first =
      "POST /api/plan%2Fcsv?robot=ur5&decimals=6&x=a%20b+c HTTP/1.1\r\nHost: t\r\n"
      "content-length: 2\r\nContent-Type:  application/json \r\n\r\n";
  const Head head = headOf(first + "{}GET / HTTP/1.1\r\n\r\n");
  EXPECT_EQ(head.method, "POST");
  EXPECT_EQ(head.path, "/api/plan/csv");
  EXPECT_EQ(head.query.find("robot")->second, "ur5");
  EXPECT_EQ(head.query.find("x")->second, "a b c");
  EXPECT_EQ(head.content_length, 2u);
  EXPECT_EQ(head.content_type, "application/json");
  EXPECT_EQ(head.head_bytes, first.size());  // the body and the next request stay
  EXPECT_TRUE(head.keep_alive);
  EXPECT_FALSE(head.expect_continue);
}

TEST(HttpHead, IncompleteUntilTheBlankLine) {
  const std::string whole = "GET /api/health HTTP/1.1\r\nHost: t\r\n\r\n";
  for (std::size_t cut = 0; cut < whole.size(); ++cut) {
    EXPECT_TRUE(std::holds_alternative<Incomplete>(parseHead(whole.substr(0, cut), kLimit))) << cut;
  }
  EXPECT_EQ(headOf(whole).head_bytes, whole.size());
}

TEST(HttpHead, LineEndsAndLeadingBlankLines) {
  EXPECT_EQ(headOf("GET / HTTP/1.1\nHost: t\n\n").head_bytes, 24u);
  EXPECT_EQ(headOf("\r\n\r\nGET / HTTP/1.1\r\n\r\n").path, "/");
}

TEST(HttpHead, ConnectionKeepAliveAndClose) {
  EXPECT_TRUE(headOf("GET / HTTP/1.1\r\n\r\n").keep_alive);
  EXPECT_FALSE(headOf("GET / HTTP/1.1\r\nConnection: Upgrade, close\r\n\r\n").keep_alive);
  EXPECT_FALSE(headOf("GET / HTTP/1.0\r\n\r\n").keep_alive);
  EXPECT_TRUE(headOf("GET / HTTP/1.0\r\nConnection: keep-alive\r\n\r\n").keep_alive);
  EXPECT_TRUE(headOf("POST / HTTP/1.1\r\nExpect: 100-Continue\r\n\r\n").expect_continue);
}

TEST(HttpHead, ContentLength) {
  EXPECT_EQ(headOf("POST / HTTP/1.1\r\nContent-Length: 4194304\r\n\r\n").content_length, kLimit);
  EXPECT_EQ(
      headOf("POST / HTTP/1.1\r\nContent-Length: 7\r\nContent-Length: 7\r\n\r\n").content_length,
      7u);
  EXPECT_EQ(refusalOf("POST / HTTP/1.1\r\nContent-Length: 4194305\r\n\r\n"), 413);
  EXPECT_EQ(refusalOf("POST / HTTP/1.1\r\nContent-Length: 18446744073709551616\r\n\r\n"), 413);
  EXPECT_EQ(refusalOf("POST / HTTP/1.1\r\nContent-Length: -1\r\n\r\n"), 400);
  EXPECT_EQ(refusalOf("POST / HTTP/1.1\r\nContent-Length: +1\r\n\r\n"), 400);
  EXPECT_EQ(refusalOf("POST / HTTP/1.1\r\nContent-Length: 1 2\r\n\r\n"), 400);
  EXPECT_EQ(refusalOf("POST / HTTP/1.1\r\nContent-Length: 1\r\nContent-Length: 2\r\n\r\n"), 400);
  EXPECT_EQ(refusalOf("POST / HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n"), 501);
  // The limit is the caller's (the studio's --max-body-kib); the body is never waited for.
  EXPECT_EQ(refusalOf("POST / HTTP/1.1\r\nContent-Length: 5\r\n\r\n", 4), 413);
}

TEST(HttpHead, MalformedOrOversizedHeads) {
  EXPECT_EQ(refusalOf("GET / HTTP/1.1 extra\r\n\r\n"), 400);
  EXPECT_EQ(refusalOf("GET  / HTTP/1.1\r\n\r\n"), 400);
  EXPECT_EQ(refusalOf("G(T / HTTP/1.1\r\n\r\n"), 400);
  EXPECT_EQ(refusalOf("GET / HTTP/3\r\n\r\n"), 505);
  EXPECT_EQ(refusalOf("GET / FTP/1.1\r\n\r\n"), 400);
  EXPECT_EQ(refusalOf("GET * HTTP/1.1\r\n\r\n"), 400);
  EXPECT_EQ(refusalOf("GET /a\x01 HTTP/1.1\r\n\r\n"), 400);
  EXPECT_EQ(refusalOf("GET / HTTP/1.1\r\nX: a\x7f\r\n\r\n"), 400);
  EXPECT_EQ(refusalOf("GET / HTTP/1.1\r\n: empty name\r\n\r\n"), 400);
  EXPECT_EQ(refusalOf("GET / HTTP/1.1\r\nExpect: something\r\n\r\n"), 417);
  EXPECT_EQ(refusalOf("GET /" + std::string(kMaxRequestLine, 'a')), 414);
  EXPECT_EQ(refusalOf("GET / HTTP/1.1\r\nX: " + std::string(kMaxHead, 'a')), 431);
  std::string many = "GET / HTTP/1.1\r\n";
  for (std::size_t i = 0; i <= kMaxFields; ++i) many += "X: 1\r\n";
  EXPECT_EQ(refusalOf(many + "\r\n"), 431);
  EXPECT_EQ(refusalOf(std::string(kMaxRequestLine + 1, '\n')), 400);
}

}  // namespace
}  // namespace pickplace::studio::http
