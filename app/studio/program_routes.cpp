// The task routes: GET /api/task, POST /api/task/parse, POST /api/task/yaml, and the plan and
// simulate routes over the same task bodies.
#include <fmt/format.h>

#include <filesystem>

#include "pickplace/formats/robot_file.hpp"
#include "pickplace/formats/task_file.hpp"
#include "pickplace/formats/yaml_json.hpp"
#include "studio/plan_json.hpp"
#include "studio/routes.hpp"

namespace pickplace::studio {
namespace {

constexpr const char* kRequestSource = "<request>";

bool isBuiltinRobot(const std::string& name) {
  for (const auto& builtin : builtinRobotNames()) {
    if (builtin == name) return true;
  }
  return false;
}

/// A document that did not read: 413 past the size limits, 400 otherwise.
tl::unexpected<ApiError> documentError(const Error& error) {
  return apiFail(error.kind == ErrorKind::Limit ? kPayloadTooLarge : kBadRequest, error);
}

/// The document as (unordered) json; invalid UTF-8 from a request is replaced, not thrown on.
nlohmann::json plainJson(const nlohmann::ordered_json& document) {
  return nlohmann::json::parse(
      document.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

/// The name an edit envelope gives its file, for messages only (the server opens nothing by it):
/// its last path part, printable ASCII, at most 120 characters; "<request>" when it has none.
std::string sourceName(const nlohmann::ordered_json& original) {
  if (!original.contains("source") || !original["source"].is_string()) return kRequestSource;
  std::string name = original["source"].get<std::string>();
  if (const auto slash = name.find_last_of("/\\"); slash != std::string::npos) {
    name = name.substr(slash + 1);
  }
  std::string out;
  for (const char c : name) {
    if (c >= 0x20 && c < 0x7f && out.size() < 120) out += c;
  }
  return out.empty() ? kRequestSource : out;
}

/// The page writes a program's "- grip" and "- release" as {grip: null}: where the original has
/// the short form at that step, the edited document keeps it (the file is not rewritten there).
void keepShortSteps(nlohmann::ordered_json& edited, const nlohmann::ordered_json& original) {
  if (!edited.is_object() || !original.is_object() || !edited.contains("program") ||
      !original.contains("program") || !edited["program"].is_array() ||
      !original["program"].is_array()) {
    return;
  }
  auto& steps = edited["program"];
  const auto& before = original["program"];
  for (size_t i = 0; i < steps.size() && i < before.size(); ++i) {
    if (!before[i].is_string()) continue;
    const std::string name = before[i].get<std::string>();
    if (steps[i].is_object() && steps[i].size() == 1 && steps[i].contains(name) &&
        steps[i][name].is_null()) {
      steps[i] = name;
    }
  }
}

std::string trimmed(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  const auto last = text.find_last_not_of(" \t\r\n");
  return text.substr(first, last - first + 1);
}

}  // namespace

bool isEditEnvelope(const nlohmann::ordered_json& body) {
  return body.is_object() && body.size() == 2 && body.contains("task") &&
         body.contains("original") && body["original"].is_object() &&
         body["original"].contains("yaml") && body["original"]["yaml"].is_string();
}

ApiResult<EditedText> editedText(const nlohmann::ordered_json& envelope) {
  EditedText out;
  out.source = sourceName(envelope["original"]);
  out.document = envelope["task"];
  if (!out.document.is_object()) {
    return apiFail(kBadRequest, "task: expected the task document (a JSON object)");
  }
  const std::string& original = envelope["original"]["yaml"].get_ref<const std::string&>();
  auto original_document = yamlToJson(original, out.source);
  if (!original_document) return documentError(original_document.error());
  keepShortSteps(out.document, *original_document);
  auto text = patchYaml(original, out.document, out.source);
  if (!text) return documentError(text.error());
  out.yaml = std::move(*text);
  return out;
}

ApiResult<ParsedTask> readTaskBody(
    const StudioConfig& /*config: its robot is in startup.robot_files*/, const TaskSource& startup,
    const std::string& body) {
  ParsedTask parsed;
  const std::string text = trimmed(body);
  if (text.empty() || text == "{}") {
    parsed.yaml = std::string(defaultTaskYaml());
    parsed.source = "<default program>";
  } else if (text.front() == '{') {
    auto document = parseRequestJson<nlohmann::ordered_json>(text);
    if (!document) return tl::unexpected(document.error());
    if (isEditEnvelope(*document)) {
      // The user's file as edited: read under its name, messages at its own lines.
      auto edited = editedText(*document);
      if (!edited) return tl::unexpected(edited.error());
      parsed.document = std::move(edited->document);
      parsed.yaml = std::move(edited->yaml);
      parsed.source = std::move(edited->source);
    } else {
      parsed.document = std::move(*document);
      // Planned from its YAML form, so line numbers in messages match the file "save" writes.
      parsed.yaml = jsonToYaml(parsed.document);
      parsed.source = kRequestSource;
    }
  } else {
    parsed.yaml = body;
    parsed.source = kRequestSource;
  }
  if (parsed.document.is_null()) {
    auto document = yamlToJson(parsed.yaml, parsed.source);
    if (!document) return documentError(document.error());
    parsed.document = std::move(*document);
  }
  if (!parsed.document.is_object()) {
    return apiFail(kBadRequest, "a task must be a mapping (robot, objects, tasks, ...)");
  }

  // The robot: a built-in one, or a robot file the server read at start-up (the start-up task's
  // and --robot), by the name given. The reader asks for it by the very value it reads, so
  // the check cannot see another key than the reader, and no request opens a file.
  bool robot_refused = false;
  TaskReadOptions options;
  options.opens_no_files = true;
  options.robot_lookup = [&](const std::string& name) -> Result<RobotModel> {
    if (auto it = startup.robot_files.find(name); it != startup.robot_files.end()) {
      return *it->second;
    }
    if (isBuiltinRobot(name)) return loadRobot(name);
    robot_refused = true;
    return fail(
        fmt::format("'{}': the studio loads built-in robots ({}) or the robot it was "
                    "started with",
                    name, fmt::join(builtinRobotNames(), ", ")));
  };
  // Meshes: only those of the start-up task, read at start-up (checkTask).
  options.mesh_lookup = [&](const std::string& file) -> Result<TriangleMesh> {
    if (auto it = startup.mesh_files.find(file); it != startup.mesh_files.end()) {
      return *it->second;
    }
    return fail(fmt::format(
        "'{}': the studio reads the mesh files the task it was started with names, at start-up "
        "(and no other): start `pickplace serve` with a task that names it, or use a box, "
        "cylinder or sphere",
        file));
  };
  auto task = parseTaskYaml(parsed.yaml, parsed.source, options);
  if (!task && robot_refused) return apiFail(kBadRequest, task.error().message);
  if (!task) {
    ApiError error = apiError(kUnprocessable, task.error());
    error.details["stage"] = "task";
    error.details["section"] = sectionOf(task.error().location);
    return tl::unexpected(error);
  }
  parsed.task = std::make_shared<TaskFile>(std::move(*task));
  return parsed;
}

std::string sectionOf(const ErrorLocation& location) {
  // The field's first key when it is a list entry of one: "tasks[0].place.xyz" -> "tasks.0".
  for (const std::string_view list : {"tasks", "objects", "obstacles", "program"}) {
    const std::string_view field = location.field;
    if (!field.starts_with(list) || field.substr(list.size()).find('[') != 0) continue;
    const auto close = field.find(']', list.size());
    if (close == std::string_view::npos) continue;
    const std::string_view index = field.substr(list.size() + 1, close - list.size() - 1);
    return fmt::format("{}.{}", list, index);
  }
  if (location.task >= 0) return fmt::format("tasks.{}", location.task);
  if (location.step >= 0) return fmt::format("program.{}", location.step);
  return "";
}

ApiResult<nlohmann::json> taskRoute(const TaskSource& startup, bool want_default) {
  const bool use_default = want_default || startup.text.empty();
  const std::string yaml = use_default ? std::string(defaultTaskYaml()) : startup.text;
  const std::string source = use_default ? "default program" : startup.name;
  auto document = yamlToJson(yaml, source);
  if (!document) return apiFail(kInternalError, document.error());
  nlohmann::json j;
  j["source"] = source;
  j["yaml"] = yaml;
  j["document"] = plainJson(*document);
  return j;
}

ApiResult<nlohmann::json> taskParseRoute(const StudioConfig& config, const TaskSource& startup,
                                         const std::string& body) {
  if (trimmed(body).empty()) return apiFail(kBadRequest, "the body is empty: send task YAML");
  ApiResult<nlohmann::ordered_json> document;
  if (trimmed(body).front() == '{') {
    document = parseRequestJson<nlohmann::ordered_json>(body);
  } else if (auto yaml = yamlToJson(body, kRequestSource)) {
    document = std::move(*yaml);
  } else {
    document = documentError(yaml.error());
  }
  if (!document) return tl::unexpected(document.error());
  if (!document->is_object()) {
    return apiFail(kBadRequest, "a task must be a mapping (robot, objects, tasks, ...)");
  }
  nlohmann::json j;
  j["document"] = plainJson(*document);
  j["yaml"] = body;
  auto parsed = readTaskBody(config, startup, body);
  j["valid"] = parsed.has_value();
  if (!parsed) {
    // Why it is not valid, placed as an error answer places it.
    const ApiError& error = parsed.error();
    j["message"] = error.message;
    j["kind"] = errorKindJson(error);
    j["location"] = errorLocationJson(error.location);
    if (error.details.contains("section")) j["section"] = error.details["section"];
  }
  return j;
}

ApiResult<nlohmann::json> taskYamlRoute(const std::string& body) {
  auto document = parseRequestJson<nlohmann::ordered_json>(trimmed(body).empty() ? "{}" : body);
  if (!document) return tl::unexpected(document.error());
  if (isEditEnvelope(*document)) {
    auto edited = editedText(*document);
    if (!edited) return tl::unexpected(edited.error());
    return nlohmann::json{{"yaml", edited->yaml}};
  }
  if (!document->is_object()) return apiFail(kBadRequest, "the task document must be an object");
  return nlohmann::json{{"yaml", jsonToYaml(*document)}};
}

std::optional<std::pair<std::string, std::string>> taskRobotFile(const TaskSource& startup) {
  if (startup.text.empty()) return std::nullopt;
  auto document = yamlToJson(startup.text, startup.name);
  if (!document || !document->is_object() || !document->contains("robot") ||
      !(*document)["robot"].is_string()) {
    return std::nullopt;
  }
  const std::string name = (*document)["robot"].get<std::string>();
  if (isBuiltinRobot(name)) return std::nullopt;
  std::filesystem::path path(name);
  if (path.is_relative()) path = std::filesystem::path(startup.name).parent_path() / path;
  return std::pair{name, path.string()};
}

Result<void> checkTask(const StudioConfig& config, TaskSource& startup) {
  TaskReadOptions options;
  const std::filesystem::path base_dir = std::filesystem::path(startup.name).parent_path();
  options.base_dir = base_dir.string();
  // The meshes the file names, read here once, by the name as written (relative to its folder).
  options.mesh_lookup = [&](const std::string& file) -> Result<TriangleMesh> {
    std::filesystem::path path(file);
    if (path.is_relative()) path = base_dir / path;
    PICKPLACE_TRY(TriangleMesh mesh, readMeshFile(path.string()));
    startup.mesh_files[file] = std::make_shared<const TriangleMesh>(mesh);
    return mesh;
  };
  auto task = parseTaskYaml(startup.text, startup.name, options);
  if (!task) return tl::unexpected(task.error());
  (void)config;
  return {};
}

}  // namespace pickplace::studio
