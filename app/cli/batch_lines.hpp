#pragma once
// One line of `fk --batch` or `ik --batch` in, one JSON line out: every line is answered (an
// error line {"error", "line"} for bad input) and nothing a line holds can stop the batch.
#include <optional>
#include <string>
#include <string_view>

#include "pickplace/kinematics/ik.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace::cli {

struct BatchAnswer {
  std::string json;  ///< one line, no newline; empty for a blank input line
  bool bad_input = false;
  bool unsolved = false;  ///< ik: no solution chosen
};

struct FkBatchOptions {
  bool deg = false;     ///< joint values in degrees
  bool mm = false;      ///< lengths of the answer in mm
  bool frames = false;  ///< every link frame too
};
BatchAnswer fkBatchLine(const RobotModel& model, std::string_view line, int line_number,
                        const FkBatchOptions& options);

struct IkBatchOptions {
  bool mm = false;  ///< translations of 16-number lines in mm
  bool all = false;
  JointVector reference = JointVector::Zero();
  std::optional<Branch> branch;
};
/// A line is 16 numbers (a 4x4 matrix, row-major) or a JSON object with "matrix" (4x4) as fk
/// --batch writes it (its "length_unit" says m or mm; an fk error line is answered with an
/// error).
BatchAnswer ikBatchLine(const IkSolver& solver, std::string_view line, int line_number,
                        const IkBatchOptions& options);

/// Longest line a batch reads [bytes]; a longer one is answered with an error.
inline constexpr std::size_t kMaxBatchLineBytes = 64 * 1024;

}  // namespace pickplace::cli
