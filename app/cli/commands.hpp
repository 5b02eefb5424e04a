#pragma once
// Each subcommand registers itself on the root app; one file per command.
#include <CLI/CLI.hpp>
#include <string>

#include "pickplace/robot/robot_model.hpp"

namespace pickplace::cli {

void addRobotCommand(CLI::App& app);    // robot_command.cpp
void addFkCommand(CLI::App& app);       // fk_command.cpp
void addIkCommand(CLI::App& app);       // ik_command.cpp
void addTrajCommand(CLI::App& app);     // traj_command.cpp
void addPlanCommands(CLI::App& app);    // plan_command.cpp: plan, simulate, new
void addServeCommand(CLI::App& app);    // serve_command.cpp
void addDiagramCommand(CLI::App& app);  // diagram_command.cpp
void addExportCommand(CLI::App& app);   // export_command.cpp
/// `robot export` on the robot command (robot_export_command.cpp).
void addRobotExportCommand(CLI::App& robot);

/// `robot show` for a general chain (URDF): origins, axes and limits (robot_export_command.cpp).
std::string chainText(const RobotModel& model);

}  // namespace pickplace::cli
