#include "cli/batch_lines.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "cli/cli_util.hpp"
#include "cli/kinematics_answers.hpp"
#include "pickplace/core/text.hpp"
#include "pickplace/core/units.hpp"

namespace pickplace::cli {
namespace {

BatchAnswer errorLine(const std::string& message, int line_number) {
  return {dumpJson({{"error", message}, {"line", line_number}}), true, false};
}

/// Blank lines are skipped; too long or not UTF-8 is an error with its column.
std::optional<BatchAnswer> refuseLine(std::string_view line, int line_number) {
  if (line.size() > kMaxBatchLineBytes) {
    return errorLine(fmt::format("line {}: {} bytes, more than the {} a line may have", line_number,
                                 line.size(), kMaxBatchLineBytes),
                     line_number);
  }
  if (const auto bad = firstInvalidUtf8(line)) {
    return errorLine(
        fmt::format("line {}, column {}: not UTF-8 text (byte 0x{:02X})", line_number,
                    textPosition(line, *bad).column, static_cast<unsigned char>(line[*bad])),
        line_number);
  }
  return std::nullopt;
}

bool blank(std::string_view line) {
  return line.find_first_not_of(" \t\r") == std::string_view::npos;
}

/// The pose of a JSON line as fk --batch writes it: {"matrix": 4x4, "length_unit": "m"|"mm"}.
Result<Pose> poseOfFkLine(const std::string& line, double default_scale, const std::string& what) {
  const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    return fail(fmt::format("{}: not a JSON object: '{}'", what, quoteInput(line)));
  }
  if (const auto error = j.find("error"); error != j.end()) {
    return fail(
        fmt::format("{}: the input line is an error: {}", what,
                    quoteInput(error->is_string() ? error->get<std::string>() : dumpJson(*error))));
  }
  const auto matrix = j.find("matrix");
  if (matrix == j.end() || !matrix->is_array() || matrix->size() != 4) {
    return fail(fmt::format("{}: expected \"matrix\": 4 rows of 4 numbers", what));
  }
  std::string numbers;
  for (const auto& row : *matrix) {
    if (!row.is_array() || row.size() != 4) {
      return fail(fmt::format("{}: expected \"matrix\": 4 rows of 4 numbers", what));
    }
    for (const auto& value : row) {
      if (!value.is_number()) return fail(fmt::format("{}: \"matrix\" holds a non-number", what));
      numbers += fmt::format("{} ", value.get<double>());
    }
  }
  double scale = default_scale;
  if (const auto unit = j.find("length_unit"); unit != j.end()) {
    if (*unit == "m") {
      scale = 1.0;
    } else if (*unit == "mm") {
      scale = kMmToM;
    } else {
      return fail(fmt::format("{}: \"length_unit\" must be \"m\" or \"mm\"", what));
    }
  }
  return parseMatrix(numbers, scale, what);
}

}  // namespace

BatchAnswer fkBatchLine(const RobotModel& model, std::string_view line, int line_number,
                        const FkBatchOptions& options) {
  if (auto refused = refuseLine(line, line_number)) return *refused;
  if (blank(line)) return {};
  auto q = parseJointVector(std::string(line), options.deg ? kDegToRad : 1.0,
                            fmt::format("line {}", line_number));
  if (!q) return errorLine(q.error().message, line_number);
  nlohmann::json j = fkJson(model, *q, options.frames, options.mm ? 1e3 : 1.0);
  j["line"] = line_number;
  return {dumpJson(j), false, false};
}

BatchAnswer ikBatchLine(const IkSolver& solver, std::string_view line, int line_number,
                        const IkBatchOptions& options) {
  if (auto refused = refuseLine(line, line_number)) return *refused;
  if (blank(line)) return {};
  const std::string text(line);
  const std::string what = fmt::format("line {}", line_number);
  const double scale = options.mm ? kMmToM : 1.0;
  const bool json = text[text.find_first_not_of(" \t")] == '{';
  auto X = json ? poseOfFkLine(text, scale, what) : parseMatrix(text, scale, what);
  if (!X) return errorLine(X.error().message, line_number);
  const Solved s = solve(solver, *X, options.reference, options.branch);
  nlohmann::json j = solvedJson(solver, s, options.all);
  j["line"] = line_number;
  const bool invalid = s.result.diagnostics.failure == IkFailure::InvalidPose;
  return {dumpJson(j), invalid, !invalid && s.chosen == nullptr};
}

}  // namespace pickplace::cli
