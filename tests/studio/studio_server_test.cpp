// The server over real sockets against what issue 18 found: Range past the body, slow clients
// holding the workers, a bad Content-Length answered only after the read timeout, pipelined
// requests lost, form bodies over 8192 bytes refused. Raw sockets, so the test sends exactly
// the bytes it means. No timing assertions: every wait is for a condition, with a generous
// bound; the few "before N s" bounds stand for "before the read timeout the old server had".
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "pickplace/formats/embedded_files.hpp"
#include "studio/server.hpp"
#include "studio/studio.hpp"

namespace pickplace::studio {
namespace {

using nlohmann::json;
using std::chrono::milliseconds;
using std::chrono::seconds;

/// A server on an ephemeral loopback port, running on its own thread.
class RunningServer {
 public:
  explicit RunningServer(ServerOptions options = {}, StudioConfig config = {})
      : studio_(*Studio::create(config)) {
    options.host = "127.0.0.1";
    options.port = 0;
    server_ = std::make_unique<Server>(studio_, options);
    EXPECT_TRUE(server_->bind());
    thread_ = std::thread([this] { server_->run(); });
  }
  ~RunningServer() {
    server_->stop();
    thread_.join();
  }
  int port() const { return server_->port(); }

 private:
  Studio studio_;
  std::unique_ptr<Server> server_;
  std::thread thread_;
};

/// A client socket: send bytes, read answers (each bounded by a receive timeout).
class Client {
 public:
  explicit Client(int port, seconds timeout = seconds(30)) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<std::uint16_t>(port));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0;
    setTimeout(timeout);
  }
  ~Client() { ::close(fd_); }
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  bool connected() const { return connected_; }
  void setTimeout(seconds timeout) {
    timeval tv{static_cast<time_t>(timeout.count()), 0};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
  }
  bool send(const std::string& bytes) {
    return ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL) ==
           static_cast<ssize_t>(bytes.size());
  }

  struct Answer {
    int status = 0;
    std::string head;
    std::string body;
    std::string header(const std::string& name) const {
      const auto at = head.find("\r\n" + name + ": ");
      if (at == std::string::npos) return "";
      const auto start = at + name.size() + 4;
      return head.substr(start, head.find("\r\n", start) - start);
    }
  };

  /// The next answer (head and Content-Length bytes of body); nothing when the connection
  /// closes or the receive timeout passes first.
  std::optional<Answer> answer(bool head_only = false) {
    std::size_t end = 0;
    while ((end = buffer_.find("\r\n\r\n")) == std::string::npos) {
      if (!receive()) return std::nullopt;
    }
    Answer a;
    a.head = buffer_.substr(0, end + 2);
    a.status = std::stoi(a.head.substr(9, 3));
    const std::string length = a.header("Content-Length");
    const std::size_t size = head_only || length.empty() ? 0 : std::stoul(length);
    while (buffer_.size() < end + 4 + size) {
      if (!receive()) return std::nullopt;
    }
    a.body = buffer_.substr(end + 4, size);
    buffer_.erase(0, end + 4 + size);
    return a;
  }

  /// True when the server closes the connection (before the receive timeout).
  bool closedByServer() {
    while (receive()) {
    }
    return closed_;
  }

 private:
  bool receive() {
    char chunk[65536];
    const ssize_t n = ::recv(fd_, chunk, sizeof(chunk), 0);
    if (n == 0) closed_ = true;
    if (n <= 0) return false;
    buffer_.append(chunk, static_cast<std::size_t>(n));
    return true;
  }
  int fd_ = -1;
  bool connected_ = false;
  bool closed_ = false;
  std::string buffer_;
};

std::string get(const std::string& path, const std::string& fields = "") {
  return "GET " + path + " HTTP/1.1\r\nHost: t\r\n" + fields + "\r\n";
}

std::string post(const std::string& path, const std::string& body, const std::string& fields = "") {
  return "POST " + path + " HTTP/1.1\r\nHost: t\r\nContent-Length: " + std::to_string(body.size()) +
         "\r\n" + fields + "\r\n" + body;
}

std::string healthBody() {
  RunningServer server;
  Client client(server.port());
  client.send(get("/api/health"));
  return client.answer()->body;
}

TEST(StudioServerSecurity, RangeIsIgnoredAndNeverReadsPastTheBody) {
  // Was: 206 with 4001 bytes (29 of answer, the rest server heap); past the end of app.js,
  // 200 with Content-Length 18446744072710243762.
  RunningServer server;
  Client client(server.port());
  ASSERT_TRUE(client.send(get("/api/health", "Range: bytes=0-4000\r\n")));
  auto health = client.answer();
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  EXPECT_EQ(health->body, R"({"ok":true,"version":")" PICKPLACE_VERSION R"("})");
  EXPECT_EQ(health->header("Content-Length"), std::to_string(health->body.size()));
  EXPECT_EQ(health->header("Accept-Ranges"), "none");
  const auto files = embedded::webFiles();
  const auto script = embedded::find(files, "app.js");
  for (const std::string range : {"bytes=99999999-", "bytes=-5", "bytes=5-1", "bytes=0-0,9-9"}) {
    SCOPED_TRACE(range);
    ASSERT_TRUE(client.send(get("/app.js", "Range: " + range + "\r\n")));
    auto answer = client.answer();
    ASSERT_TRUE(answer);
    EXPECT_EQ(answer->status, script ? 200 : 404);
    EXPECT_EQ(answer->header("Content-Length"), std::to_string(answer->body.size()));
    if (script) {
      EXPECT_EQ(answer->body, std::string(*script));
    }
  }
}

TEST(StudioServerSecurity, PipelinedRequestsAreAllAnsweredInOrder) {
  // Was: only the first of three answered.
  RunningServer server;
  Client client(server.port());
  ASSERT_TRUE(client.send(get("/api/health") + post("/api/fk", R"({"q": [0, 0, 0, 0, 0, 0]})") +
                          get("/api/robots", "Connection: close\r\n")));
  auto first = client.answer();
  auto second = client.answer();
  auto third = client.answer();
  ASSERT_TRUE(first && second && third);
  EXPECT_EQ(json::parse(first->body)["ok"], true);
  EXPECT_TRUE(json::parse(second->body).contains("position")) << second->body;
  EXPECT_TRUE(json::parse(third->body).contains("robots")) << third->body;
  EXPECT_EQ(third->header("Connection"), "close");
  EXPECT_TRUE(client.closedByServer());
}

TEST(StudioServerSecurity, ABadContentLengthIsRefusedAtOnce) {
  // Was: 413 only after the 10 s read timeout. The head alone is sent; the answer must come
  // before the old server's timeout, and the connection close.
  RunningServer server;
  const std::pair<const char*, int> cases[] = {
      {"99999999999999999999999", 413}, {"4194305", 413}, {"-1", 400}, {"12abc", 400}, {"", 400}};
  for (const auto& [length, status] : cases) {
    SCOPED_TRACE(length);
    Client client(server.port(), seconds(8));
    ASSERT_TRUE(client.send(std::string("POST /api/plan HTTP/1.1\r\nHost: t\r\nContent-Length: ") +
                            length + "\r\n\r\n"));
    auto answer = client.answer();
    ASSERT_TRUE(answer) << "no answer before the old server's 10 s read timeout";
    EXPECT_EQ(answer->status, status);
    EXPECT_EQ(json::parse(answer->body)["status"], status);
    EXPECT_TRUE(client.closedByServer());
  }
  // Two different lengths, and a chunked body, are refused too.
  Client twice(server.port());
  twice.send("POST /api/plan HTTP/1.1\r\nContent-Length: 2\r\nContent-Length: 3\r\n\r\n{}");
  EXPECT_EQ(twice.answer()->status, 400);
  Client chunked(server.port());
  chunked.send("POST /api/plan HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n2\r\n{}\r\n0\r\n\r\n");
  EXPECT_EQ(chunked.answer()->status, 501);
}

TEST(StudioServerSecurity, SlowClientsDoNotLockOthersOut) {
  // Was: four connections sending a header line every 2 s held the four workers; /api/health
  // waited 25 s. Here 16 clients trickle a header line every 100 ms until health is answered.
  ServerOptions options;
  options.threads = 4;
  RunningServer server(options);
  std::vector<std::unique_ptr<Client>> slow;
  for (int i = 0; i < 16; ++i) {
    slow.push_back(std::make_unique<Client>(server.port()));
    ASSERT_TRUE(slow.back()->send("GET /api/health HTTP/1.1\r\n"));
  }
  std::atomic<bool> done{false};
  std::thread trickle([&] {
    while (!done) {
      for (auto& client : slow) client->send("X-Slow: 1\r\n");
      std::this_thread::sleep_for(milliseconds(100));
    }
  });
  Client client(server.port(), seconds(20));
  ASSERT_TRUE(client.send(get("/api/health")));
  auto answer = client.answer();
  done = true;
  trickle.join();
  ASSERT_TRUE(answer) << "no answer while slow clients were connected";
  EXPECT_EQ(answer->status, 200);
}

TEST(StudioServerSecurity, AStalledRequestIsAnswered408AndClosed) {
  ServerOptions options;
  options.header_timeout = milliseconds(200);
  options.body_timeout = milliseconds(200);
  RunningServer server(options);
  Client head(server.port());
  ASSERT_TRUE(head.send("GET /api/health HTTP/1.1\r\nHost: t\r\n"));
  auto answer = head.answer();
  ASSERT_TRUE(answer);
  EXPECT_EQ(answer->status, 408);
  EXPECT_NE(answer->body.find("request head"), std::string::npos) << answer->body;
  EXPECT_TRUE(head.closedByServer());
  Client body(server.port());
  ASSERT_TRUE(body.send("POST /api/fk HTTP/1.1\r\nContent-Length: 10\r\n\r\n{\"q\""));
  answer = body.answer();
  ASSERT_TRUE(answer);
  EXPECT_EQ(answer->status, 408);
  EXPECT_NE(answer->body.find("request body"), std::string::npos) << answer->body;
  EXPECT_TRUE(body.closedByServer());
}

TEST(StudioServerSecurity, IdleConnectionsCannotFillTheServer) {
  ServerOptions options;
  options.max_connections = 16;
  RunningServer server(options);
  std::vector<std::unique_ptr<Client>> idle;
  for (int i = 0; i < 64; ++i) idle.push_back(std::make_unique<Client>(server.port()));
  // Half of them have started a request and stalled.
  for (int i = 0; i < 32; ++i) idle[static_cast<std::size_t>(i)]->send("GET / HTTP/1.1\r\n");
  Client client(server.port(), seconds(20));
  ASSERT_TRUE(client.send(get("/api/health")));
  auto answer = client.answer();
  ASSERT_TRUE(answer);
  EXPECT_EQ(answer->status, 200);
}

TEST(StudioServerSecurity, BodiesUpToTheLimitWhateverTheirType) {
  // Was: form-encoded bodies over 8192 bytes got 413 (httplib's compiled-in limit).
  StudioConfig config;
  config.max_body_bytes = 100'000;
  RunningServer server({}, config);
  Client client(server.port());
  std::string form;
  while (form.size() < 20'000) form += "a=1&";
  ASSERT_TRUE(
      client.send(post("/api/fk", form, "Content-Type: application/x-www-form-urlencoded\r\n")));
  auto answer = client.answer();
  ASSERT_TRUE(answer);
  EXPECT_EQ(answer->status, 400);  // read, and found not to be JSON
  EXPECT_NE(answer->body.find("not valid JSON"), std::string::npos) << answer->body;
  // Exactly at the limit is read; one byte more is refused.
  ASSERT_TRUE(client.send(post("/api/fk", std::string(100'000, ' '))));
  EXPECT_EQ(client.answer()->status, 400);  // {"q"} missing, but read
  Client over(server.port());
  ASSERT_TRUE(over.send(post("/api/fk", std::string(100'001, ' '))));
  EXPECT_EQ(over.answer()->status, 413);
}

TEST(StudioServerSecurity, ExpectContinueAndHttp10) {
  RunningServer server;
  Client client(server.port());
  const std::string body = R"({"q": [0, 0, 0, 0, 0, 0]})";
  ASSERT_TRUE(client.send("POST /api/fk HTTP/1.1\r\nExpect: 100-continue\r\nContent-Length: " +
                          std::to_string(body.size()) + "\r\n\r\n"));
  auto go_on = client.answer(true);
  ASSERT_TRUE(go_on);
  EXPECT_EQ(go_on->status, 100);
  ASSERT_TRUE(client.send(body));
  auto answer = client.answer();
  ASSERT_TRUE(answer);
  EXPECT_EQ(answer->status, 200);
  // HTTP/1.0 closes after the answer unless asked to keep alive; HEAD has no body.
  Client old(server.port());
  ASSERT_TRUE(old.send("HEAD /api/health HTTP/1.0\r\n\r\n"));
  answer = old.answer(true);
  ASSERT_TRUE(answer);
  EXPECT_EQ(answer->status, 200);
  EXPECT_EQ(answer->header("Content-Length"), std::to_string(healthBody().size()));
  EXPECT_TRUE(old.closedByServer());
}

TEST(StudioServerSecurity, MalformedHeadsAreRefused) {
  RunningServer server;
  const std::pair<std::string, int> cases[] = {
      {"GARBAGE\r\n\r\n", 400},
      {"GET /api/health HTTP/2.0\r\n\r\n", 505},
      {"GET api/health HTTP/1.1\r\n\r\n", 400},
      {"GET /api/health HTTP/1.1\r\n folded\r\n\r\n", 400},
      {"GET /api/health HTTP/1.1\r\nNo colon\r\n\r\n", 400},
      {"GET /" + std::string(9000, 'a') + " HTTP/1.1\r\n\r\n", 414},
      {"GET / HTTP/1.1\r\nX: " + std::string(20000, 'a') + "\r\n\r\n", 431},
  };
  for (const auto& [request, status] : cases) {
    SCOPED_TRACE(request.substr(0, 40));
    Client client(server.port());
    ASSERT_TRUE(client.send(request));
    auto answer = client.answer();
    ASSERT_TRUE(answer);
    EXPECT_EQ(answer->status, status);
    EXPECT_TRUE(client.closedByServer());
  }
  // A client that hangs up halfway does not disturb the next one.
  {
    Client gone(server.port());
    gone.send("POST /api/fk HTTP/1.1\r\nContent-Length: 100\r\n\r\n{");
  }
  Client client(server.port());
  ASSERT_TRUE(client.send(get("/api/health")));
  EXPECT_EQ(client.answer()->status, 200);
}

}  // namespace
}  // namespace pickplace::studio
