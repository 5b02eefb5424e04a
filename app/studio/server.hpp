#pragma once
// The studio over HTTP/1.1: one thread owns every connection (poll), reads each request whole
// under deadlines, and hands complete requests to a pool of workers that run Studio::handle.
// A slow or idle client costs a socket and a buffer, never a worker; answers are sent by the
// same thread without blocking. docs/studio.md ("Limits and security") has the numbers.
//
// Why not cpp-httplib's server (Debian's 0.11, a compiled library): it gives each connection a
// worker for its whole life with blocking reads, so four slow clients hold all four workers;
// its read timeout is per read, never per request; it reads past a refused Content-Length
// until the timeout; it loses pipelined requests; its Range code reads past a sized body; and
// its form-body limit of 8192 bytes is compiled in. httplib still decodes the URL and query.
#include <chrono>
#include <cstddef>
#include <memory>
#include <string>

#include "pickplace/core/error.hpp"
#include "studio/studio.hpp"

namespace pickplace::studio {

struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 8080;   ///< 0 picks a free port
  bool log = false;  ///< one line per request on stderr
  int threads = 4;   ///< worker threads (Studio::handle)
  /// From a request's first byte to the end of its head (request line and header fields).
  std::chrono::milliseconds header_timeout{10'000};
  /// From the end of the head to the last byte of the body.
  std::chrono::milliseconds body_timeout{30'000};
  /// A kept-alive connection between requests.
  std::chrono::milliseconds idle_timeout{5'000};
  /// To send one answer.
  std::chrono::milliseconds write_timeout{30'000};
  /// Open connections at most; past it the one that has waited longest for its request's
  /// bytes is closed to make room.
  std::size_t max_connections = 128;
};

class Server {
 public:
  Server(const Studio& studio, ServerOptions options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  /// Binds the socket; the error says why it failed (port in use, bad host).
  Result<void> bind();
  /// The port bound (after bind()).
  int port() const;
  /// Serves until stop() is called (from another thread). Requires bind().
  void run();
  /// Thread-safe; run() returns soon after, with every connection closed.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pickplace::studio
