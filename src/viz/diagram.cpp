// The kinematic diagram: the scene and the layout worked out first (diagram_scene.cpp), then
// the layers painted one over the other (diagram_painters.hpp: links, joint axes, dimensions,
// frames, labels, legend, DH table).
#include "pickplace/viz/diagram.hpp"

#include <fmt/format.h>

#include <string>

#include "pickplace/viz/svg_writer.hpp"
#include "viz/diagram_painters.hpp"
#include "viz/diagram_scene.hpp"
#include "viz/diagram_style.hpp"

namespace pickplace {

Result<DiagramView> parseDiagramView(std::string_view text) {
  if (text == "iso") return DiagramView::Iso;
  if (text == "front") return DiagramView::Front;
  if (text == "side") return DiagramView::Side;
  if (text == "top") return DiagramView::Top;
  return fail(fmt::format("view '{}' is not iso, front, side or top", text));
}

std::string_view diagramViewName(DiagramView view) {
  switch (view) {
    case DiagramView::Iso:
      return "iso";
    case DiagramView::Front:
      return "front";
    case DiagramView::Side:
      return "side";
    case DiagramView::Top:
      return "top";
  }
  return "iso";
}

ViewProjection ViewProjection::of(DiagramView view) {
  ViewProjection p;
  switch (view) {
    case DiagramView::Front:  // the camera on +x looking at the base
      p.right = Vector3::UnitY();
      p.up = Vector3::UnitZ();
      break;
    case DiagramView::Side:  // the camera on -y
      p.right = Vector3::UnitX();
      p.up = Vector3::UnitZ();
      break;
    case DiagramView::Top:
      p.right = Vector3::UnitX();
      p.up = Vector3::UnitY();
      break;
    case DiagramView::Iso: {
      const Vector3 eye = Vector3(1, -1, 1).normalized();
      p.right = Vector3::UnitZ().cross(eye).normalized();
      p.up = eye.cross(p.right);
      break;
    }
  }
  p.toward_viewer = p.right.cross(p.up);
  return p;
}

Diagram kinematicDiagram(const RobotModel& model, const JointVector& q,
                         const DiagramOptions& options) {
  const detail::DiagramScene scene = detail::diagramScene(model, q);
  Diagram out;
  out.layout = detail::fitLayout(scene, options);

  const std::string title = options.title.empty()
                                ? fmt::format("{} — kinematic structure ({} view)", model.name(),
                                              diagramViewName(options.view))
                                : options.title;
  SvgWriter svg(options.width, options.height, title);
  detail::Painter paint(svg, out.layout);
  svg.style(fmt::format("text {{ font-family: {}; fill: #222; }}", detail::kFont));
  svg.rect({0, 0}, options.width, options.height, {{"fill", "white"}});

  detail::paintTitle(paint, model, q, scene.modified, title);
  detail::paintBase(paint, scene);
  detail::paintLinks(paint, scene);
  detail::paintJointAxes(paint, model, scene);
  detail::paintDimensions(paint, scene);
  detail::paintFrames(paint, scene);
  detail::paintFrameLabels(paint, scene);
  detail::paintJointLabels(paint, scene);
  detail::paintLegend(paint, options);
  if (options.dh_table) detail::paintDhTable(paint, model, q, scene, options);

  out.svg = svg.str();
  return out;
}

}  // namespace pickplace
