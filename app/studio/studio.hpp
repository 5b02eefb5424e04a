#pragma once
// The studio's request handling, without sockets: `Studio::handle(request) -> response` serves
// the JSON API and the web bundle. server.hpp puts it behind cpp-httplib; the tests call it
// directly. Thread-safe: handle() may run on several server threads at once.
//
// Routes (docs/studio.md has the bodies and answers):
//   GET  /api/health          {"ok": true, "version": ...}
//   GET  /api/robot           the model: DH rows, limits, frames, named poses (SI units)
//   GET  /api/robots          the built-in robot names
//   POST /api/fk              {"q": [6 rad]} -> TCP pose, every link frame, manipulability
//   POST /api/ik              {"pose": {...}, "reference": [6 rad]} -> every branch, nearest
//   POST /api/jog             {"q", "axis", "frame", "step"} -> one Cartesian step of the TCP
//                             (fk, ik and jog take the task's "tool" and "base" poses too)
//   GET  /api/task            the task the server started with (YAML text and JSON)
//   POST /api/plan            a task (JSON or YAML text; empty or {} = default) -> the plan
//   POST /api/simulate        the same task -> the simulated run
//   POST /api/export?format=F the same task -> the program for the robot's controller (text)
//   GET  /*                   the web bundle (embedded, or --web-root DIR from disk)
// Every error is JSON {"error": "...", "status": N, "kind", "location"}; handle() never throws.
#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pickplace/core/error.hpp"

namespace pickplace::studio {

struct Request {
  std::string method = "GET";  ///< "GET", "POST", ...
  std::string path = "/";      ///< decoded path without the query
  std::map<std::string, std::string> query;
  std::string body;
  std::string content_type;
};

struct Response {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::map<std::string, std::string> headers;
};

struct StudioConfig {
  /// The robot when a request names none: a built-in name or a robot file (YAML or URDF).
  std::string robot = "seed6r";
  /// For a URDF robot: the tip link (empty: the only chain's) and more mesh folders.
  std::string tip;
  std::vector<std::string> mesh_paths;
  /// The task file given to `serve TASK`; empty for the default program.
  std::string task_file;
  /// Serve the web bundle from this folder instead of the embedded copy (development).
  std::string web_root;
  /// Request bodies over this size are refused with 413.
  std::size_t max_body_bytes = 4u << 20;
};

class Studio {
 public:
  /// Loads the robot and the task file; the error names what failed.
  static Result<Studio> create(const StudioConfig& config);

  Response handle(const Request& request) const noexcept;

  const StudioConfig& config() const;

  Studio(Studio&&) noexcept;
  Studio& operator=(Studio&&) noexcept;
  ~Studio();

 private:
  struct Impl;
  explicit Studio(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// An error response of the server itself: {"error": message, "status": status, "kind":
/// "bad_input" (null for a 500), "location": {}}.
Response errorResponse(int status, const std::string& message);

/// The MIME type for a file name, by extension ("application/octet-stream" when unknown).
std::string mimeType(const std::string& path);

/// The bundle-relative path for a URL path ("/" -> "index.html"), or an empty string when the
/// path would leave the bundle (".." segments, backslashes, NUL, absolute paths).
std::string bundlePath(const std::string& url_path);

}  // namespace pickplace::studio
