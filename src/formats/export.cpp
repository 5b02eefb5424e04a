// exportProgram: the plan as controller instructions, handed to the format's writer.
#include "pickplace/formats/export.hpp"

#include "formats/export_program.hpp"

namespace pickplace {

std::string_view exportFormatName(ExportFormat format) {
  return kExportFormatNames[static_cast<std::size_t>(format)];
}

std::optional<ExportFormat> parseExportFormat(std::string_view name) {
  for (std::size_t i = 0; i < kExportFormatNames.size(); ++i) {
    if (kExportFormatNames[i] == name) return static_cast<ExportFormat>(i);
  }
  return std::nullopt;
}

Result<ExportedProgram> exportProgram(const Plan& plan, ExportFormat format,
                                      const ExportOptions& options) {
  if (plan.sample_times.empty()) return fail("the plan has no samples to export");
  const exporting::ControllerProgram program = exporting::buildControllerProgram(plan, format);
  switch (format) {
    case ExportFormat::Urscript:
      return exporting::writeUrscript(program, options);
    case ExportFormat::Rapid:
      return exporting::writeRapid(program, options);
    case ExportFormat::Krl:
      return exporting::writeKrl(program, options);
    case ExportFormat::JointTrajectory:
      return exporting::writeJointTrajectory(program, options);
  }
  return fail("unknown export format");
}

}  // namespace pickplace
