// The kinematic diagram's words around the drawing: the title with the joint values and units
// above, the legend of the symbols and the scale bar below.
#include <fmt/format.h>

#include <string>
#include <vector>

#include "viz/diagram_painters.hpp"
#include "viz/diagram_style.hpp"

namespace pickplace::detail {
namespace {

const char* viewNote(DiagramView view) {
  switch (view) {
    case DiagramView::Front:
      return "from +x, looking along −x: y →, z ↑";
    case DiagramView::Side:
      return "from −y, looking along +y: x →, z ↑";
    case DiagramView::Top:
      return "from above, looking down −z: x →, y ↑";
    case DiagramView::Iso:
      return "isometric, eye on (1, −1, 1): z ↑";
  }
  return "";
}

/// The largest of the 1-2-5 steps [m] that stays under 160 px.
double scaleBarLength(double scale) {
  double bar_m = 0.001;
  for (double step : {0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0}) {
    if (step * scale <= 160) bar_m = step;
  }
  return bar_m;
}

}  // namespace

void paintTitle(Painter& p, const RobotModel& model, const JointVector& q, bool modified,
                const std::string& title) {
  // The title and the line that says what is drawn and in which units.
  std::vector<std::string> q_deg;
  for (int i = 0; i < kDof; ++i) q_deg.push_back(deg(q[i]));
  p.svg.beginGroup({{"id", "title"}});
  p.svg.text({24, 30}, title, {{"font-size", "20"}, {"font-weight", "bold"}});
  p.svg.text({24, 52},
             fmt::format("q = ({})° · {} DH · lengths in mm, angles in degrees",
                         fmt::join(q_deg, ", "), modified ? "modified (Craig)" : "standard"),
             {{"font-size", "12.5"}, {"fill", "#444"}});
  if (!model.withinLimits(q)) {
    p.svg.text({24, 68}, "q is outside the joint limits",
               {{"font-size", "12.5"}, {"fill", "#c0392b"}});
  }
  p.svg.endGroup();
}

void paintLegend(Painter& p, const DiagramOptions& options) {
  SvgWriter& svg = p.svg;
  svg.beginGroup({{"id", "legend"}});
  const double ly = options.height - kLegendHeight + 8;
  double lx = 24;
  for (size_t c = 0; c < 3; ++c) {
    p.arrow({lx, ly}, {lx + 30, ly}, kAxisColour[c], "legend", 2.4);
    svg.text({lx + 36, ly}, kAxisName[c], {{"font-size", "13"}, {"dy", "0.35em"}});
    lx += 58;
  }
  p.endOnSymbol({lx + 6, ly}, true, "#444", 5);
  svg.text({lx + 16, ly}, "toward the viewer", {{"font-size", "12"}, {"dy", "0.35em"}});
  lx += 132;
  p.endOnSymbol({lx + 6, ly}, false, "#444", 5);
  svg.text({lx + 16, ly}, "away", {{"font-size", "12"}, {"dy", "0.35em"}});
  lx += 60;
  svg.rect({lx, ly - 6}, 26, 12, {{"fill", "#cfd8dc"}, {"stroke", "#607d8b"}});
  svg.text({lx + 32, ly}, "joint axis", {{"font-size", "12"}, {"dy", "0.35em"}});
  lx += 102;
  svg.line({lx, ly}, {lx + 26, ly}, {{"stroke", kAColour}, {"stroke-width", "1.5"}});
  svg.text({lx + 32, ly}, "a: along x",
           {{"font-size", "12"}, {"dy", "0.35em"}, {"fill", kAColour}});
  lx += 104;
  svg.line({lx, ly}, {lx + 26, ly}, {{"stroke", kDColour}, {"stroke-width", "1.5"}});
  svg.text({lx + 32, ly}, "d: along z",
           {{"font-size", "12"}, {"dy", "0.35em"}, {"fill", kDColour}});
  const double bar_m = scaleBarLength(p.layout.scale);
  const double by = ly + 26, bar_px = bar_m * p.layout.scale;
  svg.line({24, by}, {24 + bar_px, by}, {{"stroke", "#222"}, {"stroke-width", "2"}});
  svg.line({24, by - 5}, {24, by + 5}, {{"stroke", "#222"}, {"stroke-width", "1.5"}});
  svg.line({24 + bar_px, by - 5}, {24 + bar_px, by + 5},
           {{"stroke", "#222"}, {"stroke-width", "1.5"}});
  svg.text({30 + bar_px, by},
           fmt::format("{} mm (drawn to scale) · orthographic {} view, {}", mm(bar_m),
                       diagramViewName(options.view), viewNote(options.view)),
           {{"font-size", "12"}, {"dy", "0.35em"}});
  svg.endGroup();
}

}  // namespace pickplace::detail
