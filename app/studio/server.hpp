#pragma once
// The studio behind cpp-httplib: every request goes to Studio::handle; httplib's own errors
// (unparsable requests, bodies over the limit) come back as JSON too.
#include <functional>
#include <memory>
#include <string>

#include "pickplace/core/error.hpp"
#include "studio/studio.hpp"

namespace pickplace::studio {

struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 8080;   ///< 0 picks a free port
  bool log = false;  ///< one line per request on stderr
  int threads = 4;   ///< worker threads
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
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pickplace::studio
