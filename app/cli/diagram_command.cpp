// pickplace diagram: the kinematic structure diagram of a robot model as SVG.
#include <fmt/format.h>

#include "cli/cli_util.hpp"
#include "cli/commands.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/viz/diagram.hpp"

namespace pickplace::cli {
namespace {

struct DiagramCommandOptions {
  std::string robot;
  std::string q;
  bool deg = false;
  std::string view = "iso";
  std::string output;
  std::string title;
  bool no_table = false;
  double width = 1000;
  double height = 720;
};

}  // namespace

void addDiagramCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "diagram",
      "kinematic structure diagram (SVG): links, joint axes, every DH frame (x, y, z = red, "
      "green, blue) with its label, the DH lengths as dimensions and the DH table");
  auto options = std::make_shared<DiagramCommandOptions>();
  addRobotOption(*cmd, options->robot);
  cmd->add_option("--q", options->q,
                  "six joint values, comma-separated (rad, or deg with --deg); default: the "
                  "robot's home pose");
  cmd->add_flag("--deg", options->deg, "--q is in degrees");
  cmd->add_option("--view", options->view,
                  "iso | front (from +x: y right, z up) | side (from -y: x right, z up) | top (x "
                  "right, y up)")
      ->capture_default_str();
  cmd->add_option("-o,--output", options->output, "SVG file to write (atomically), - for stdout")
      ->required();
  cmd->add_option("--title", options->title, "title text (default: robot and view)");
  cmd->add_flag("--no-table", options->no_table, "leave out the DH table inset");
  cmd->add_option("--width", options->width, "page width [px]")
      ->check(CLI::Range(400.0, 4000.0))
      ->capture_default_str();
  cmd->add_option("--height", options->height, "page height [px]")
      ->check(CLI::Range(300.0, 4000.0))
      ->capture_default_str();
  cmd->callback([options] {
    const RobotModel model = loadRobotOrDie(options->robot);
    if (!model.hasDh()) {
      die(
          fmt::format("{}: the diagram draws DH frames, and this robot is a general chain (URDF); "
                      "`pickplace robot export --format dh-yaml` writes its DH rows where it has "
                      "them",
                      options->robot));
    }
    const JointVector q =
        options->q.empty()
            ? model.home()
            : orDie(parseJointVector(options->q, options->deg ? kDegToRad : 1.0, "--q"));
    DiagramOptions diagram_options;
    diagram_options.view = orDie(parseDiagramView(options->view));
    diagram_options.width = options->width;
    diagram_options.height = options->height;
    diagram_options.dh_table = !options->no_table;
    diagram_options.title = options->title;
    writeOutput(options->output, kinematicDiagram(model, q, diagram_options).svg);
  });
}

}  // namespace pickplace::cli
