#include "studio/server.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "studio/http_request.hpp"

namespace pickplace::studio {
namespace {

using Clock = std::chrono::steady_clock;

/// After an answer that closes the connection, the bytes a client still sends (the body of a
/// refused request) are read and dropped for this long, so that closing does not reset the
/// connection before the client has read the answer.
constexpr auto kLingerTime = std::chrono::seconds(2);
constexpr std::size_t kReadChunk = 64 * 1024;
constexpr const char* kContinue = "HTTP/1.1 100 Continue\r\n\r\n";

/// The answer as bytes: status line, fields, body (none for HEAD). Never compressed, never
/// ranged: Range is ignored (the whole body, 200), as RFC 9110 allows.
std::string serialize(const Response& response, bool head_only, bool keep_alive) {
  std::string out =
      fmt::format("HTTP/1.1 {} {}\r\nContent-Type: {}\r\nContent-Length: {}\r\n", response.status,
                  http::reasonPhrase(response.status), response.content_type, response.body.size());
  for (const auto& [key, value] : response.headers) out += fmt::format("{}: {}\r\n", key, value);
  out += "Accept-Ranges: none\r\n";
  out += keep_alive ? "Connection: keep-alive\r\n\r\n" : "Connection: close\r\n\r\n";
  if (!head_only) out += response.body;
  return out;
}

/// What every worker answers when even building the answer failed (memory).
constexpr std::string_view kInternalErrorAnswer =
    "HTTP/1.1 500 Internal Server Error\r\nContent-Type: application/json\r\n"
    "Content-Length: 39\r\nConnection: close\r\n\r\n{\"error\":\"internal error\",\"status\":500}";

void closeFd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

struct Job {
  std::uint64_t connection = 0;
  Request request;
  bool head_only = false;
  bool keep_alive = true;
};

struct Done {
  std::uint64_t connection = 0;
  std::string bytes;
  bool close = false;
};

struct Connection {
  enum class State {
    Reading,   ///< waiting for (the rest of) a request
    Working,   ///< a worker has its request
    Writing,   ///< sending an answer
    Lingering  ///< answer sent, write side shut: dropping what still comes, then closing
  };
  int fd = -1;
  State state = State::Reading;
  std::string in;                  ///< received bytes not yet taken by a request
  std::optional<http::Head> head;  ///< parsed head whose body is still coming
  bool started = false;            ///< bytes of the next request have come
  std::string out;
  std::size_t sent = 0;
  bool close_after = false;
  Clock::time_point deadline;
  Clock::time_point reading_since;  ///< for choosing whom to close when full
};

}  // namespace

struct Server::Impl {
  const Studio& studio;
  ServerOptions options;
  int listen_fd = -1;
  int wake_fd = -1;
  int bound_port = -1;
  std::atomic<bool> stopping{false};

  std::mutex jobs_mutex;
  std::condition_variable jobs_ready;
  std::deque<Job> jobs;
  bool workers_stop = false;

  std::mutex done_mutex;
  std::vector<Done> done;

  std::mutex log_mutex;

  std::map<std::uint64_t, Connection> connections;
  std::uint64_t next_id = 1;

  Impl(const Studio& s, ServerOptions o) : studio(s), options(std::move(o)) {
    wake_fd = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  }
  ~Impl() {
    closeFd(listen_fd);
    closeFd(wake_fd);
  }

  void wake() const {
    const std::uint64_t one = 1;
    [[maybe_unused]] const auto written = ::write(wake_fd, &one, sizeof(one));
  }

  void worker();
  void loop();
  /// Accepts what is waiting; false when out of file descriptors.
  bool acceptAll(Clock::time_point now);
  void readFrom(std::uint64_t id, Connection& c, Clock::time_point now);
  void advance(std::uint64_t id, Connection& c, Clock::time_point now);
  void answer(Connection& c, std::string bytes, bool close, Clock::time_point now);
  void writeTo(Connection& c, Clock::time_point now);
  void startReading(Connection& c, Clock::time_point now);
  void expire(Connection& c, Clock::time_point now);
  void finishDone(Clock::time_point now);
};

void Server::Impl::worker() {
  for (;;) {
    Job job;
    {
      std::unique_lock lock(jobs_mutex);
      jobs_ready.wait(lock, [&] { return workers_stop || !jobs.empty(); });
      if (workers_stop) return;
      job = std::move(jobs.front());
      jobs.pop_front();
    }
    Done result{job.connection, {}, !job.keep_alive};
    try {
      const Response response = studio.handle(job.request);
      result.bytes = serialize(response, job.head_only, job.keep_alive);
      if (options.log) {
        std::lock_guard lock(log_mutex);
        std::cerr << fmt::format("{} {} -> {} ({} bytes)\n", job.request.method, job.request.path,
                                 response.status, response.body.size());
      }
    } catch (...) {
      result.bytes = std::string(kInternalErrorAnswer);
      result.close = true;
    }
    {
      std::lock_guard lock(done_mutex);
      done.push_back(std::move(result));
    }
    wake();
  }
}

void Server::Impl::startReading(Connection& c, Clock::time_point now) {
  c.state = Connection::State::Reading;
  c.head.reset();
  c.out.clear();
  c.sent = 0;
  c.reading_since = now;
  c.started = !c.in.empty();
  c.deadline = now + (c.started ? options.header_timeout : options.idle_timeout);
}

void Server::Impl::answer(Connection& c, std::string bytes, bool close, Clock::time_point now) {
  c.state = Connection::State::Writing;
  c.out = std::move(bytes);
  c.sent = 0;
  c.close_after = close;
  c.deadline = now + options.write_timeout;
  writeTo(c, now);
}

/// Takes complete requests out of the buffer: a refusal is answered here, a request goes to
/// the workers. Pipelined requests wait in the buffer until the answer before them is sent.
void Server::Impl::advance(std::uint64_t id, Connection& c, Clock::time_point now) {
  if (c.state != Connection::State::Reading) return;
  if (!c.head) {
    auto parsed = http::parseHead(c.in, studio.config().max_body_bytes);
    if (std::holds_alternative<http::Incomplete>(parsed)) return;
    if (auto* refusal = std::get_if<http::Refusal>(&parsed)) {
      const Response response = errorResponse(refusal->status, refusal->message);
      answer(c, serialize(response, false, false), true, now);
      return;
    }
    c.head = std::get<http::Head>(std::move(parsed));
    c.in.erase(0, c.head->head_bytes);
    c.deadline = now + options.body_timeout;
    if (c.head->expect_continue && c.in.size() < c.head->content_length) {
      // 25 bytes on a connection with nothing else to send: the socket buffer takes them.
      [[maybe_unused]] const auto sent = ::send(
          c.fd, kContinue, std::char_traits<char>::length(kContinue), MSG_NOSIGNAL | MSG_DONTWAIT);
    }
  }
  if (c.in.size() < c.head->content_length) return;
  Job job;
  job.connection = id;
  job.request.method = c.head->method;
  job.request.path = c.head->path;
  for (const auto& [key, value] : c.head->query) job.request.query.emplace(key, value);
  job.request.content_type = c.head->content_type;
  job.request.body = c.in.substr(0, c.head->content_length);
  c.in.erase(0, c.head->content_length);
  job.head_only = c.head->method == "HEAD";
  job.keep_alive = c.head->keep_alive;
  c.head.reset();
  c.state = Connection::State::Working;
  {
    std::lock_guard lock(jobs_mutex);
    jobs.push_back(std::move(job));
  }
  jobs_ready.notify_one();
}

void Server::Impl::readFrom(std::uint64_t id, Connection& c, Clock::time_point now) {
  char buffer[kReadChunk];
  const ssize_t n = ::recv(c.fd, buffer, sizeof(buffer), MSG_DONTWAIT);
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return;
  if (n <= 0) {
    closeFd(c.fd);
    return;
  }
  if (c.state == Connection::State::Lingering) return;  // dropped
  const std::string_view chunk(buffer, static_cast<std::size_t>(n));
  c.in.append(chunk);
  if (!c.started && !c.head) {
    c.started = true;
    c.deadline = now + options.header_timeout;
  }
  // A head can only complete with a line end; one that grows past the limits must be refused.
  if (c.head || chunk.find('\n') != std::string_view::npos || c.in.size() > http::kMaxHead) {
    advance(id, c, now);
  }
}

void Server::Impl::writeTo(Connection& c, Clock::time_point now) {
  while (c.sent < c.out.size()) {
    const ssize_t n =
        ::send(c.fd, c.out.data() + c.sent, c.out.size() - c.sent, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      closeFd(c.fd);
      return;
    }
    c.sent += static_cast<std::size_t>(n);
  }
  if (c.close_after) {
    ::shutdown(c.fd, SHUT_WR);
    c.state = Connection::State::Lingering;
    c.in.clear();
    c.out.clear();
    c.deadline = now + kLingerTime;
    return;
  }
  startReading(c, now);
}

void Server::Impl::expire(Connection& c, Clock::time_point now) {
  if (c.state == Connection::State::Reading && (c.started || c.head)) {
    const char* what = c.head ? "the request body" : "the request head";
    const auto limit = c.head ? options.body_timeout : options.header_timeout;
    const Response response =
        errorResponse(408, fmt::format("{} did not arrive within {} ms", what, limit.count()));
    answer(c, serialize(response, false, false), true, now);
    return;
  }
  closeFd(c.fd);  // idle, a stalled reader of an answer, or done lingering
}

void Server::Impl::finishDone(Clock::time_point now) {
  std::vector<Done> finished;
  {
    std::lock_guard lock(done_mutex);
    finished.swap(done);
  }
  for (Done& d : finished) {
    auto it = connections.find(d.connection);
    if (it == connections.end()) continue;
    Connection& c = it->second;
    answer(c, std::move(d.bytes), d.close, now);
    if (c.fd >= 0 && c.state == Connection::State::Reading) advance(it->first, c, now);
  }
}

bool Server::Impl::acceptAll(Clock::time_point now) {
  for (int accepted = 0; accepted < 64; ++accepted) {
    const int fd = ::accept4(listen_fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return errno != EMFILE && errno != ENFILE;
    const int yes = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof(yes));
    if (connections.size() >= options.max_connections) {
      // Full: close the connection that has waited longest for its request to come.
      auto oldest = connections.end();
      for (auto it = connections.begin(); it != connections.end(); ++it) {
        const auto state = it->second.state;
        if (state != Connection::State::Reading && state != Connection::State::Lingering) continue;
        if (oldest == connections.end() || it->second.reading_since < oldest->second.reading_since)
          oldest = it;
      }
      if (oldest == connections.end()) {
        ::close(fd);
        continue;
      }
      closeFd(oldest->second.fd);
      connections.erase(oldest);
    }
    Connection c;
    c.fd = fd;
    startReading(c, now);
    connections.emplace(next_id++, std::move(c));
  }
  return true;
}

void Server::Impl::loop() {
  std::vector<pollfd> fds;
  std::vector<std::uint64_t> ids;
  auto listen_paused_until = Clock::time_point::min();
  while (!stopping.load()) {
    const auto now = Clock::now();
    fds.clear();
    ids.clear();
    fds.push_back({wake_fd, POLLIN, 0});
    const bool listening = now >= listen_paused_until;
    if (listening) fds.push_back({listen_fd, POLLIN, 0});
    auto next_deadline = now + std::chrono::seconds(1);
    for (auto& [id, c] : connections) {
      short events = 0;
      if (c.state == Connection::State::Reading || c.state == Connection::State::Lingering) {
        events = POLLIN;
      } else if (c.state == Connection::State::Writing) {
        events = POLLOUT;
      } else {
        continue;  // a worker has it: no deadline, nothing to read until it is answered
      }
      fds.push_back({c.fd, events, 0});
      ids.push_back(id);
      next_deadline = std::min(next_deadline, c.deadline);
    }
    const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(next_deadline - now);
    const int ready =
        ::poll(fds.data(), fds.size(), static_cast<int>(std::max<long>(wait.count(), 0) + 1));
    if (ready < 0 && errno != EINTR) break;
    const auto after = Clock::now();
    if (fds[0].revents & POLLIN) {
      std::uint64_t count = 0;
      [[maybe_unused]] const auto got = ::read(wake_fd, &count, sizeof(count));
    }
    finishDone(after);
    const std::size_t first_connection = listening ? 2 : 1;
    for (std::size_t i = first_connection; i < fds.size(); ++i) {
      auto it = connections.find(ids[i - first_connection]);
      if (it == connections.end()) continue;
      Connection& c = it->second;
      if (c.fd < 0) continue;
      if (fds[i].revents & (POLLERR | POLLNVAL)) {
        closeFd(c.fd);
      } else if (fds[i].revents & (POLLIN | POLLHUP)) {
        if (c.state == Connection::State::Reading || c.state == Connection::State::Lingering) {
          readFrom(it->first, c, after);
        }
      } else if (fds[i].revents & POLLOUT) {
        if (c.state == Connection::State::Writing) writeTo(c, after);
      }
      if (c.fd >= 0 && c.state != Connection::State::Working && after >= c.deadline) {
        expire(c, after);
      }
    }
    std::erase_if(connections, [](const auto& entry) { return entry.second.fd < 0; });
    // Out of descriptors, the listener stays readable: pause it rather than spin.
    if (listening && (fds[1].revents & POLLIN) && !acceptAll(after)) {
      listen_paused_until = after + std::chrono::milliseconds(100);
    }
  }
  for (auto& [id, c] : connections) closeFd(c.fd);
  connections.clear();
}

Server::Server(const Studio& studio, ServerOptions options)
    : impl_(std::make_unique<Impl>(studio, std::move(options))) {}

Server::~Server() = default;

Result<void> Server::bind() {
  Impl& impl = *impl_;
  if (impl.options.port < 0 || impl.options.port > 65535) {
    return fail(fmt::format("--port {}: expected 0..65535", impl.options.port));
  }
  const auto cannot = [&] {
    return fail(fmt::format("cannot listen on {}:{} (address in use, or not an address here)",
                            impl.options.host, impl.options.port));
  };
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  const std::string service = std::to_string(impl.options.port);
  if (::getaddrinfo(impl.options.host.c_str(), service.c_str(), &hints, &found) != 0) {
    return cannot();
  }
  for (addrinfo* a = found; a != nullptr && impl.listen_fd < 0; a = a->ai_next) {
    int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    // SO_REUSEADDR only: with SO_REUSEPORT a second studio on the same port would start
    // without an error and share the port with the first.
    const int yes = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
    if (::bind(fd, a->ai_addr, a->ai_addrlen) == 0 && ::listen(fd, SOMAXCONN) == 0) {
      impl.listen_fd = fd;
    } else {
      closeFd(fd);
    }
  }
  ::freeaddrinfo(found);
  if (impl.listen_fd < 0 || impl.wake_fd < 0) return cannot();
  sockaddr_storage address{};
  socklen_t length = sizeof(address);
  ::getsockname(impl.listen_fd, reinterpret_cast<sockaddr*>(&address), &length);
  impl.bound_port =
      ntohs(address.ss_family == AF_INET6 ? reinterpret_cast<sockaddr_in6*>(&address)->sin6_port
                                          : reinterpret_cast<sockaddr_in*>(&address)->sin_port);
  return {};
}

int Server::port() const {
  return impl_->bound_port;
}

void Server::run() {
  Impl& impl = *impl_;
  if (impl.listen_fd < 0) return;
  std::vector<std::thread> workers;
  const int threads = std::max(1, impl.options.threads);
  for (int i = 0; i < threads; ++i) workers.emplace_back([&impl] { impl.worker(); });
  impl.loop();
  {
    std::lock_guard lock(impl.jobs_mutex);
    impl.workers_stop = true;
    impl.jobs.clear();
  }
  impl.jobs_ready.notify_all();
  for (auto& worker : workers) worker.join();
  impl.done.clear();
}

void Server::stop() {
  impl_->stopping = true;
  impl_->wake();
}

}  // namespace pickplace::studio
