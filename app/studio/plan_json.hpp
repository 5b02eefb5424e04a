#pragma once
// Task bodies of the API read into task files, shared by the task, plan and simulate routes.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "pickplace/program/task.hpp"
#include "studio/routes.hpp"

namespace pickplace::studio {

struct ParsedTask {
  nlohmann::ordered_json document;  ///< the task file's structure, as sent or as parsed
  std::string yaml;                 ///< the text that was parsed
  std::string source;               ///< "<request>" or "<default program>"
  std::shared_ptr<const TaskFile> task;
};

/// An edit envelope: {"task": the document as edited, "original": {"yaml": the user's text,
/// "source": its file name}} (the page sends it for a file it loaded). Its text is the user's
/// own, edited in place (patchYaml): comments, key order and line numbers are the file's.
bool isEditEnvelope(const nlohmann::ordered_json& body);
struct EditedText {
  nlohmann::ordered_json document;  ///< the task as edited ("- grip" kept where the file has it)
  std::string yaml;                 ///< the user's text edited to read as `document`
  std::string source;               ///< the file's name (its last path part), for messages
};
ApiResult<EditedText> editedText(const nlohmann::ordered_json& envelope);

/// Reads a task body (see routes.hpp). 400 for a malformed body or a robot the studio may not
/// load; 422 when the task file is invalid, with "stage": "task" and the form's "section".
ApiResult<ParsedTask> readTaskBody(const StudioConfig& config, const TaskSource& startup,
                                   const std::string& body);

/// The part of the form an error belongs to: "tasks.0" for a field under tasks[0] (likewise
/// objects[i], obstacles[i] and program[i]), else the task or program step the planner names; ""
/// for none.
std::string sectionOf(const ErrorLocation& location);

/// The resolved scene of a task for drawing: objects (name, size [m], grasp frame matrix), the
/// obstacles ({"name", "kind": "box"|"cylinder"|"sphere"|"mesh", "matrix": X_WO rows (a box's
/// and a cylinder's bottom face centre, a sphere's centre, a mesh's origin; z up), "color" as
/// written or null; box "size" [x, y, height]; cylinder "radius", "height"; sphere "radius";
/// mesh "mesh" (its name as written), "vertices" [[x, y, z]] in X_WO and "triangles" [[i, j,
/// k]]), all in m, and the table top [m] or null.
nlohmann::json sceneJson(const TaskFile& task);

}  // namespace pickplace::studio
