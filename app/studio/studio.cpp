#include "studio/studio.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>

#include "pickplace/formats/atomic_file.hpp"
#include "pickplace/formats/embedded_files.hpp"
#include "pickplace/formats/json.hpp"
#include "pickplace/formats/robot_file.hpp"
#include "studio/routes.hpp"

#ifndef PICKPLACE_VERSION
#define PICKPLACE_VERSION "dev"
#endif

namespace pickplace::studio {
namespace {

// Shown when the binary was built without the web bundle (npm missing): never a blank page.
constexpr const char* kNoBundlePage = R"(<!doctype html>
<html><head><meta charset="utf-8"><title>pickplace studio</title></head>
<body style="font-family: sans-serif; margin: 3em">
<h1>pickplace studio</h1>
<p>This binary was built without the web bundle. Run <code>bash scripts/build_web.sh</code>
and rebuild, or start the server with <code>--web-root web/dist</code>.</p>
<p>The JSON API works: <a href="/api/robot">/api/robot</a>.</p>
</body></html>
)";

bool isBuiltinName(const std::string& name) {
  for (const auto& builtin : builtinRobotNames()) {
    if (builtin == name) return true;
  }
  return false;
}

Response jsonResponse(const nlohmann::json& j, int status = kOk) {
  Response response;
  response.status = status;
  response.content_type = "application/json";
  // Invalid UTF-8 in a message (say, echoed from a file) must not make dump() throw.
  response.body = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return response;
}

/// The error answer: {"error", "status", "kind", "location"} and the error's details (stage,
/// section, ...).
Response fromError(const ApiError& error) {
  nlohmann::json j = error.details.is_object() ? error.details : nlohmann::json::object();
  j["error"] = error.message;
  j["status"] = error.status;
  j["kind"] = errorKindJson(error);
  j["location"] = errorLocationJson(error.location);
  return jsonResponse(j, error.status);
}

/// The count ?name=N (0..max), nothing when the query has no such key; 400 otherwise.
ApiResult<std::optional<std::size_t>> queryCount(const Request& request, const char* name,
                                                 std::size_t max) {
  const auto it = request.query.find(name);
  if (it == request.query.end()) return std::optional<std::size_t>{};
  const std::string& text = it->second;
  std::size_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || value > max) {
    return apiFail(kBadRequest,
                   max == SIZE_MAX
                       ? fmt::format("{}: '{}' is not a count", name, text)
                       : fmt::format("{}: '{}' is not a count from 0 to {}", name, text, max));
  }
  return std::optional<std::size_t>{value};
}

}  // namespace

/// The mesh files of the start-up robot (a URDF's), read at start-up: the only files the mesh
/// route serves, by their index in robotMeshFiles.
struct MeshFile {
  std::string content_type;
  std::string bytes;  ///< empty: not readable or over the size limit (404)
};

constexpr std::size_t kMaxMeshBytes = 64u << 20;

std::string meshContentType(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".stl") return "model/stl";
  if (ext == ".dae") return "model/vnd.collada+xml";
  if (ext == ".obj") return "model/obj";
  return "application/octet-stream";
}

std::vector<MeshFile> readMeshFiles(const RobotModel& model) {
  std::vector<MeshFile> meshes;
  for (const std::string& path : robotMeshFiles(model)) {
    MeshFile mesh{meshContentType(path), {}};
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec && size <= kMaxMeshBytes) {
      if (auto text = readTextFile(path)) mesh.bytes = std::move(*text);
    }
    meshes.push_back(std::move(mesh));
  }
  return meshes;
}

struct Studio::Impl {
  StudioConfig config;
  TaskSource task;
  std::shared_ptr<const RobotEntry> default_robot;
  std::vector<MeshFile> meshes;
  mutable std::mutex mutex;
  mutable std::map<std::string, std::shared_ptr<const RobotEntry>> robots;

  /// The robot a request names (query ?robot= or body "robot"), built-in names only: a request
  /// must not make the server read files. The default robot when none is named.
  ApiResult<std::shared_ptr<const RobotEntry>> robotFor(const std::string& name) const {
    if (name.empty() || name == default_robot->model.name() || name == config.robot) {
      return default_robot;
    }
    if (!isBuiltinName(name)) {
      return apiFail(kBadRequest, fmt::format("unknown robot '{}' (built-in robots: {})", name,
                                              fmt::join(builtinRobotNames(), ", ")));
    }
    std::lock_guard lock(mutex);
    auto it = robots.find(name);
    if (it != robots.end()) return it->second;
    auto model = loadRobot(name);
    if (!model) return apiFail(kBadRequest, model.error());
    auto entry = std::make_shared<const RobotEntry>(std::move(*model));
    robots.emplace(name, entry);
    return entry;
  }

  Response api(const Request& request) const;
  Response staticFile(const Request& request) const;
};

Studio::Studio(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Studio::Studio(Studio&&) noexcept = default;
Studio& Studio::operator=(Studio&&) noexcept = default;
Studio::~Studio() = default;

const StudioConfig& Studio::config() const {
  return impl_->config;
}

Result<Studio> Studio::create(const StudioConfig& config) {
  auto impl = std::make_unique<Impl>();
  impl->config = config;
  auto model = loadRobot(config.robot, {config.tip, config.mesh_paths, nullptr});
  if (!model) return tl::unexpected(model.error());
  impl->default_robot = std::make_shared<const RobotEntry>(std::move(*model));
  impl->meshes = readMeshFiles(impl->default_robot->model);
  if (!config.task_file.empty()) {
    std::ifstream in(config.task_file, std::ios::binary);
    if (!in) return fail(fmt::format("{}: cannot open the task file", config.task_file));
    std::ostringstream text;
    text << in.rdbuf();
    impl->task = TaskSource{text.str(), config.task_file, {}, {}};
    auto checked = checkTask(impl->config, impl->task);
    if (!checked) return tl::unexpected(checked.error());
  } else {
    impl->task = TaskSource{"", "default", {}, {}};
  }
  // The robot files requests may name, read now (requests never open files).
  if (!isBuiltinName(config.robot)) {
    impl->task.robot_files[config.robot] =
        std::make_shared<const RobotModel>(impl->default_robot->model);
  }
  if (auto startup_robot = taskRobotFile(impl->task)) {
    auto loaded = loadRobot(startup_robot->second);
    if (!loaded) return tl::unexpected(loaded.error());
    impl->task.robot_files[startup_robot->first] =
        std::make_shared<const RobotModel>(std::move(*loaded));
  }
  if (!config.web_root.empty()) {
    std::error_code ec;
    if (!std::filesystem::is_directory(config.web_root, ec)) {
      return fail(fmt::format("--web-root {}: not a folder", config.web_root));
    }
  }
  return Studio(std::move(impl));
}

Response errorResponse(int status, const std::string& message) {
  return fromError(ApiError{status, message});
}

Response Studio::handle(const Request& request) const noexcept {
  try {
    if (request.body.size() > impl_->config.max_body_bytes) {
      return errorResponse(kPayloadTooLarge,
                           fmt::format("request body of {} bytes is over the limit of {} bytes",
                                       request.body.size(), impl_->config.max_body_bytes));
    }
    if (request.path == "/api" || request.path.starts_with("/api/")) return impl_->api(request);
    if (request.method != "GET" && request.method != "HEAD") {
      return errorResponse(kMethodNotAllowed, fmt::format("{} {}: only GET serves files",
                                                          request.method, request.path));
    }
    return impl_->staticFile(request);
  } catch (const std::exception& e) {
    try {
      return errorResponse(kInternalError, fmt::format("internal error: {}", e.what()));
    } catch (...) {
    }
  } catch (...) {
  }
  Response response;
  response.status = kInternalError;
  response.body = R"({"error":"internal error","status":500,"kind":null,"location":{}})";
  return response;
}

Response Studio::Impl::api(const Request& request) const {
  const std::string& path = request.path;
  const bool get = request.method == "GET" || request.method == "HEAD";
  const bool post = request.method == "POST";

  struct Route {
    const char* path;
    const char* method;
  };
  static constexpr Route kRoutes[] = {
      {"/api/health", "GET"},    {"/api/robot", "GET"},      {"/api/robots", "GET"},
      {"/api/task", "GET"},      {"/api/fk", "POST"},        {"/api/ik", "POST"},
      {"/api/jog", "POST"},      {"/api/plan", "POST"},      {"/api/plan/csv", "POST"},
      {"/api/simulate", "POST"}, {"/api/task/yaml", "POST"}, {"/api/task/parse", "POST"},
      {"/api/export", "POST"},   {"/api/robot/mesh", "GET"}};
  const Route* route = nullptr;
  for (const Route& r : kRoutes) {
    if (path == r.path) route = &r;
  }
  if (route == nullptr) {
    return errorResponse(kNotFound, fmt::format("no API route {}", path));
  }
  const bool wants_get = std::string_view(route->method) == "GET";
  if ((wants_get && !get) || (!wants_get && !post)) {
    Response response = errorResponse(
        kMethodNotAllowed, fmt::format("{} {}: use {}", request.method, path, route->method));
    response.headers["Allow"] = route->method;
    return response;
  }

  // The robot: ?robot=NAME, or "robot" in a JSON body.
  std::string robot_name;
  if (auto it = request.query.find("robot"); it != request.query.end()) robot_name = it->second;

  if (path == "/api/health") {
    return jsonResponse({{"ok", true}, {"version", PICKPLACE_VERSION}});
  }
  if (path == "/api/robots") {
    return jsonResponse(
        {{"robots", builtinRobotNames()}, {"default", default_robot->model.name()}});
  }

  // A mesh of the start-up robot, by its index (read at start-up: no request opens a file).
  if (path == "/api/robot/mesh") {
    auto index = queryCount(request, "index", SIZE_MAX);
    if (!index) return fromError(index.error());
    if (!*index) return errorResponse(kBadRequest, "index: the mesh's number is missing");
    if (**index >= meshes.size() || meshes[**index].bytes.empty()) {
      return errorResponse(kNotFound,
                           fmt::format("no mesh {} (the robot has {} mesh file{} served)", **index,
                                       meshes.size(), meshes.size() == 1 ? "" : "s"));
    }
    Response response;
    response.content_type = meshes[**index].content_type;
    response.body = meshes[**index].bytes;
    response.headers["Cache-Control"] = "no-cache";
    return response;
  }

  // JSON routes: fk, ik and jog take a JSON object (with the task's tool and base, if sent).
  if (path == "/api/fk" || path == "/api/ik" || path == "/api/jog") {
    auto body = parseJsonObject(request.body);
    if (!body) return fromError(body.error());
    if (body->contains("robot")) {
      if (!(*body)["robot"].is_string())
        return errorResponse(kBadRequest, "robot: expected a name");
      robot_name = (*body)["robot"].get<std::string>();
    }
    auto named = robotFor(robot_name);
    if (!named) return fromError(named.error());
    auto robot = withRequestFrames(*named, *body);
    if (!robot) return fromError(robot.error());
    auto answer = path == "/api/fk"   ? fkRoute(**robot, *body)
                  : path == "/api/ik" ? ikRoute(**robot, *body)
                                      : jogRoute(**robot, *body);
    if (!answer) return fromError(answer.error());
    return jsonResponse(*answer);
  }

  auto robot = robotFor(robot_name);
  if (!robot) return fromError(robot.error());
  if (path == "/api/robot") return jsonResponse(robotJson(**robot));

  ApiResult<nlohmann::json> answer;
  if (path == "/api/task") {
    const auto wants_default = request.query.find("default");
    answer = taskRoute(task, wants_default != request.query.end() && wants_default->second != "0");
  } else if (path == "/api/plan") {
    PlanAnswerOptions options;
    auto max_samples = queryCount(request, "max_samples", SIZE_MAX);
    if (!max_samples) return fromError(max_samples.error());
    if (*max_samples) options.max_samples = **max_samples;
    auto decimals = queryCount(request, "decimals", 17);
    if (!decimals) return fromError(decimals.error());
    if (*decimals) options.decimals = static_cast<int>(**decimals);
    auto text = planRoute(config, task, request.body, options);
    if (!text) return fromError(text.error());
    Response response;
    response.body = std::move(*text);
    return response;
  } else if (path == "/api/simulate") {
    answer = simulateRoute(config, task, request.body);
  } else if (path == "/api/task/yaml") {
    answer = taskYamlRoute(request.body);
  } else if (path == "/api/task/parse") {
    answer = taskParseRoute(config, task, request.body);
  } else if (path == "/api/export") {
    auto exported = exportRoute(config, task, request.body, request.query);
    if (!exported) return fromError(exported.error());
    return std::move(*exported);
  } else if (path == "/api/plan/csv") {
    auto csv = planCsvRoute(config, task, request.body);
    if (!csv) return fromError(csv.error());
    Response response;
    response.content_type = "text/csv";
    response.body = std::move(*csv);
    response.headers["Content-Disposition"] = "attachment; filename=\"plan.csv\"";
    return response;
  } else {
    return errorResponse(kNotFound, fmt::format("no API route {}", path));
  }
  if (!answer) return fromError(answer.error());
  return jsonResponse(*answer);
}

std::string mimeType(const std::string& path) {
  static const std::pair<const char*, const char*> kTypes[] = {
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".map", "application/json"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".ico", "image/x-icon"},
      {".txt", "text/plain; charset=utf-8"},
      {".yaml", "text/yaml; charset=utf-8"},
      {".woff2", "font/woff2"},
  };
  for (const auto& [ext, type] : kTypes) {
    if (path.ends_with(ext)) return type;
  }
  return "application/octet-stream";
}

std::string bundlePath(const std::string& url_path) {
  if (url_path.empty() || url_path.front() != '/') return "";
  if (url_path.find('\0') != std::string::npos || url_path.find('\\') != std::string::npos) {
    return "";
  }
  std::string out;
  std::size_t start = 1;
  while (start <= url_path.size()) {
    std::size_t end = url_path.find('/', start);
    if (end == std::string::npos) end = url_path.size();
    const std::string segment = url_path.substr(start, end - start);
    if (segment == "..") return "";
    if (!segment.empty() && segment != ".") {
      if (segment.find(':') != std::string::npos) return "";
      if (!out.empty()) out += '/';
      out += segment;
    }
    start = end + 1;
  }
  if (out.empty() || url_path.back() == '/') out += out.empty() ? "index.html" : "/index.html";
  return out;
}

Response Studio::Impl::staticFile(const Request& request) const {
  const std::string rel = bundlePath(request.path);
  if (rel.empty()) return errorResponse(kNotFound, fmt::format("no file {}", request.path));
  Response response;
  response.content_type = mimeType(rel);
  // index.html names the bundle; it must not be cached across rebuilds.
  response.headers["Cache-Control"] = "no-cache";
  if (!config.web_root.empty()) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path root = fs::weakly_canonical(fs::path(config.web_root), ec);
    const fs::path file = fs::weakly_canonical(root / fs::path(rel), ec);
    if (ec) return errorResponse(kNotFound, fmt::format("no file {}", request.path));
    // Symlinks inside the root must not lead out of it either.
    auto [root_end, file_it] = std::mismatch(root.begin(), root.end(), file.begin(), file.end());
    if (root_end != root.end() || !fs::is_regular_file(file, ec)) {
      return errorResponse(kNotFound, fmt::format("no file {}", request.path));
    }
    std::ifstream in(file, std::ios::binary);
    if (!in) return errorResponse(kNotFound, fmt::format("no file {}", request.path));
    std::ostringstream content;
    content << in.rdbuf();
    response.body = content.str();
    return response;
  }
  const auto files = embedded::webFiles();
  if (auto data = embedded::find(files, rel)) {
    response.body = std::string(*data);
    return response;
  }
  if (files.empty() && rel == "index.html") {
    response.body = kNoBundlePage;
    return response;
  }
  return errorResponse(kNotFound, fmt::format("no file {}", request.path));
}

}  // namespace pickplace::studio
