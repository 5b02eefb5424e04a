// POST /api/export?format=F: the task body planned and written as a program for the robot's
// controller (formats/export.hpp, docs/export.md); the answer is the program's text.
#include <fmt/format.h>

#include "pickplace/formats/export.hpp"
#include "studio/routes.hpp"

namespace pickplace::studio {
namespace {

std::string queryValue(const std::map<std::string, std::string>& query, const char* key,
                       const std::string& fallback) {
  const auto it = query.find(key);
  return it == query.end() ? fallback : it->second;
}

/// A download name that cannot break the header: [A-Za-z0-9_.-] kept, anything else '_'.
std::string safeFileName(const std::string& name) {
  std::string out;
  for (const char c : name) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    out += ok ? c : '_';
  }
  return out.empty() ? "pickplace" : out;
}

}  // namespace

ApiResult<Response> exportRoute(const StudioConfig& config, const TaskSource& startup,
                                const std::string& body,
                                const std::map<std::string, std::string>& query) {
  const std::string format_name = queryValue(query, "format", "");
  const auto format = parseExportFormat(format_name);
  if (!format) {
    return apiFail(kBadRequest,
                   fmt::format("format: '{}' is not an export format; the formats are {}",
                               format_name, fmt::join(kExportFormatNames, ", ")));
  }
  const std::string part = queryValue(query, "part", *format == ExportFormat::Krl ? "src" : "");
  if (*format == ExportFormat::Krl ? part != "src" && part != "dat" : !part.empty()) {
    return apiFail(kBadRequest,
                   fmt::format("part: '{}' is not a part of a {} export{}", part, format_name,
                               *format == ExportFormat::Krl ? " (src or dat)" : ""));
  }
  auto plan = planRequest(config, startup, body);
  if (!plan) return tl::unexpected(plan.error());
  ExportOptions options;
  options.program_name = queryValue(query, "name", options.program_name);
  auto exported = exportProgram(*plan, *format, options);
  if (!exported) return apiFail(kBadRequest, exported.error().message);

  const ExportedFile& file = exported->files[part == "dat" ? 1 : 0];
  Response response;
  response.content_type =
      *format == ExportFormat::JointTrajectory ? "application/json" : "text/plain; charset=utf-8";
  response.body = file.text;
  response.headers["Content-Disposition"] = fmt::format(
      "attachment; filename=\"{}{}\"", safeFileName(options.program_name), file.extension);
  response.headers["X-Pickplace-Convention"] = exported->convention_known ? "known" : "unknown";
  if (!exported->notes.empty()) {
    std::string note = exported->notes.front();
    for (char& c : note) {
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';  // one header line
    }
    response.headers["X-Pickplace-Note"] = note;
  }
  return response;
}

}  // namespace pickplace::studio
