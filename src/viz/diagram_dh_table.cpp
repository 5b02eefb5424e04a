// The kinematic diagram's DH table inset: one row per joint in the model's convention, the
// row transform, and the TCP as FK gives it (position, tool z, manipulability).
#include <fmt/format.h>

#include <array>
#include <string>

#include "pickplace/kinematics/forward_kinematics.hpp"
#include "viz/diagram_painters.hpp"
#include "viz/diagram_style.hpp"

namespace pickplace::detail {
namespace {

constexpr double kRow = 21;  ///< px per table row

using Row = std::array<std::string, 5>;

Row headRow(bool modified) {
  return modified ? Row{"i", "αᵢ₋₁ [°]", "aᵢ₋₁ [mm]", "dᵢ [mm]", "θᵢ"}
                  : Row{"i", "θᵢ", "dᵢ [mm]", "aᵢ [mm]", "αᵢ [°]"};
}

Row dhRow(const DhRow& dh, int r, bool modified) {
  const std::string theta = thetaText(r + 1, dh.theta_offset);
  return modified ? Row{std::to_string(r + 1), deg(dh.alpha), mm(dh.a), mm(dh.d), theta}
                  : Row{std::to_string(r + 1), theta, mm(dh.d), mm(dh.a), deg(dh.alpha)};
}

/// Below the rows, from y on: the TCP as FK gives it.
void tcpLines(SvgWriter& svg, const RobotModel& model, const JointVector& q,
              const LinkFrames& frames, double tx, double y) {
  const Vector3 p = frames.tcp().translation();
  y += kRow + 6;
  svg.text({tx + 12, y},
           "TCP position in the world (FK):", {{"font-size", "12.5"}, {"font-weight", "bold"}});
  y += kRow;
  svg.text({tx + 12, y}, fmt::format("x {}   y {}   z {}  mm", mm(p.x()), mm(p.y()), mm(p.z())),
           {{"font-size", "12.5"}, {"id", "tcp-position"}});
  y += kRow;
  const Vector3 a = frames.tcp().linear().col(2);
  svg.text({tx + 12, y},
           fmt::format("tool z: ({}, {}, {})", human(a.x(), 3), human(a.y(), 3), human(a.z(), 3)),
           {{"font-size", "12.5"}});
  y += kRow;
  svg.text({tx + 12, y},
           fmt::format("manipulability: {:.4g} m³ (= |det J|)", manipulability(model, q)),
           {{"font-size", "12.5"}});
}

}  // namespace

void paintDhTable(Painter& p, const RobotModel& model, const JointVector& q,
                  const DiagramScene& scene, const DiagramOptions& options) {
  const bool modified = scene.modified;
  SvgWriter& svg = p.svg;
  const double tx = options.width - kTableWidth - 8, ty = kTitleHeight + 10;
  svg.beginGroup({{"id", "dh-table"}});
  svg.rect({tx, ty}, kTableWidth, 13 * kRow + 28,
           {{"fill", "#fafafa"}, {"stroke", "#b0bec5"}, {"rx", "6"}});
  svg.text({tx + 12, ty + 22},
           modified ? "DH parameters (modified, Craig)" : "DH parameters (standard)",
           {{"font-size", "14"}, {"font-weight", "bold"}});
  const std::array<double, 5> col = {tx + 22, tx + 76, tx + 148, tx + 222, tx + 296};
  const Row head = headRow(modified);
  double y = ty + 48;
  for (size_t c = 0; c < 5; ++c) {
    svg.text({col[c], y}, head[c],
             {{"font-size", "12.5"}, {"font-weight", "bold"}, {"text-anchor", "middle"}});
  }
  svg.line({tx + 8, y + 7}, {tx + kTableWidth - 8, y + 7}, {{"stroke", "#b0bec5"}});
  for (int r = 0; r < kDof; ++r) {
    y += kRow;
    const Row cells = dhRow(model.dh(r), r, modified);
    svg.beginGroup({{"id", fmt::format("dh-row-{}", r + 1)}, {"class", "dh-row"}});
    for (size_t c = 0; c < 5; ++c) {
      svg.text({col[c], y}, cells[c], {{"font-size", "12.5"}, {"text-anchor", "middle"}});
    }
    svg.endGroup();
  }
  y += kRow + 4;
  svg.text({tx + 12, y},
           modified ? "row i: RotX(αᵢ₋₁) TransX(aᵢ₋₁) RotZ(θᵢ) TransZ(dᵢ)"
                    : "row i: RotZ(θᵢ) TransZ(dᵢ) TransX(aᵢ) RotX(αᵢ)",
           {{"font-size", "11.5"}, {"fill", "#444"}});
  y += kRow;
  svg.text({tx + 12, y},
           modified ? "joint i turns about zᵢ; frame 6 is the flange"
                    : "joint i turns about zᵢ₋₁; frame 6 is the flange",
           {{"font-size", "11.5"}, {"fill", "#444"}});
  tcpLines(svg, model, q, scene.frames, tx, y);
  svg.endGroup();
}

}  // namespace pickplace::detail
