#include "studio/server.hpp"

#include <fmt/format.h>

#include <chrono>
#include <iostream>
#include <memory>
#include <mutex>

// httplib.h pulls in <resolv.h>, whose `_res` macro breaks Eigen's headers: nothing that
// includes Eigen may come after it.
#include <httplib.h>

namespace pickplace::studio {
namespace {

Request toStudioRequest(const httplib::Request& in) {
  Request out;
  out.method = in.method;
  out.path = in.path;
  for (const auto& [key, value] : in.params) out.query.emplace(key, value);
  out.body = in.body;
  out.content_type = in.get_header_value("Content-Type");
  return out;
}

/// Sends the body as it is, never compressed. httplib compresses every JSON and text/* body
/// for a client that accepts it, with brotli at its highest quality when the browser offers
/// "br" (every browser does): 137 ms for the page's 142 KB plan, 6.4 s for the 4.5 MB full
/// plan, 1 s for app.js, against well under a millisecond to send them over loopback. A sized
/// content provider is what httplib sends without compressing.
void apply(Response from, httplib::Response& to) {
  to.status = from.status;
  for (const auto& [key, value] : from.headers) to.set_header(key, value);
  if (from.body.empty()) {
    to.set_content("", from.content_type.c_str());
    return;
  }
  auto body = std::make_shared<const std::string>(std::move(from.body));
  to.set_content_provider(body->size(), from.content_type,
                          [body](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
                            return sink.write(body->data() + offset, length);
                          });
}

std::string statusMessage(int status) {
  switch (status) {
    case 400:
      return "bad request";
    case 404:
      return "not found";
    case 405:
      return "method not allowed";
    case 413:
      return "request body over the size limit";
    case 414:
      return "request URI too long";
    case 416:
      return "range not satisfiable";
    default:
      return fmt::format("HTTP status {}", status);
  }
}

}  // namespace

struct Server::Impl {
  const Studio& studio;
  ServerOptions options;
  httplib::Server http;
  int bound_port = -1;
  std::mutex log_mutex;

  Impl(const Studio& s, ServerOptions o) : studio(s), options(std::move(o)) {}
};

Server::Server(const Studio& studio, ServerOptions options)
    : impl_(std::make_unique<Impl>(studio, std::move(options))) {
  Impl& impl = *impl_;
  const std::size_t threads = static_cast<std::size_t>(std::max(1, impl.options.threads));
  impl.http.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  // httplib refuses larger bodies with 413 before the handler runs; handle() checks again.
  impl.http.set_payload_max_length(studio.config().max_body_bytes);
  // SO_REUSEADDR only: httplib's default also sets SO_REUSEPORT, with which a second studio on
  // the same port would start without an error and share the port with the first.
  impl.http.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, reinterpret_cast<const void*>(&yes), sizeof(yes));
  });
  impl.http.set_read_timeout(10, 0);
  impl.http.set_write_timeout(10, 0);
  impl.http.set_keep_alive_timeout(5);
  // Small answers on a kept-alive connection must not wait for Nagle's algorithm.
  impl.http.set_tcp_nodelay(true);

  const auto handler = [&impl](const httplib::Request& req, httplib::Response& res) {
    apply(impl.studio.handle(toStudioRequest(req)), res);
  };
  for (const char* pattern : {"/.*"}) {
    impl.http.Get(pattern, handler);
    impl.http.Post(pattern, handler);
    impl.http.Put(pattern, handler);
    impl.http.Patch(pattern, handler);
    impl.http.Delete(pattern, handler);
  }
  // Errors httplib produces itself (413, 400 for a malformed request, 404 for no route) get a
  // JSON body like every other error; responses that have a body already keep it.
  impl.http.set_error_handler(
      httplib::Server::HandlerWithResponse([](const httplib::Request&, httplib::Response& res) {
        // Answers of Studio::handle have a Content-Type (and their body in a content provider).
        if (!res.body.empty() || res.has_header("Content-Type")) {
          return httplib::Server::HandlerResponse::Unhandled;
        }
        apply(errorResponse(res.status, statusMessage(res.status)), res);
        return httplib::Server::HandlerResponse::Handled;
      }));
  impl.http.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
        apply(errorResponse(500, "internal error"), res);
      });
  if (impl.options.log) {
    impl.http.set_logger([&impl](const httplib::Request& req, const httplib::Response& res) {
      std::lock_guard lock(impl.log_mutex);
      std::cerr << fmt::format("{} {} -> {} ({} bytes)\n", req.method, req.path, res.status,
                               res.get_header_value("Content-Length"));
    });
  }
}

Server::~Server() = default;

Result<void> Server::bind() {
  Impl& impl = *impl_;
  if (impl.options.port < 0 || impl.options.port > 65535) {
    return fail(fmt::format("--port {}: expected 0..65535", impl.options.port));
  }
  if (impl.options.port == 0) {
    impl.bound_port = impl.http.bind_to_any_port(impl.options.host);
  } else {
    impl.bound_port =
        impl.http.bind_to_port(impl.options.host, impl.options.port) ? impl.options.port : -1;
  }
  if (impl.bound_port < 0) {
    return fail(fmt::format("cannot listen on {}:{} (address in use, or not an address here)",
                            impl.options.host, impl.options.port));
  }
  return {};
}

int Server::port() const {
  return impl_->bound_port;
}

void Server::run() {
  impl_->http.listen_after_bind();
}

void Server::stop() {
  impl_->http.stop();
}

}  // namespace pickplace::studio
