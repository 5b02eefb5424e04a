#pragma once
// The task file reader, one reader per section (private to src/formats). task_file.cpp calls
// them in the order the sections depend on each other: units and robot, motion and checks,
// frames, named poses and home, objects and table, then the tasks or the explicit program. A
// section reads its part of the YAML tree and what the sections before it have put in the
// Draft (the robot, the frames, the poses, the objects), and adds its own part.
#include <yaml-cpp/yaml.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "formats/yaml_util.hpp"
#include "formats/yaml_values.hpp"
#include "pickplace/formats/task_file.hpp"
#include "pickplace/program/task.hpp"

namespace pickplace::task_reader {

using yaml::child;

/// The tool pointing straight down: the default orientation of every pose in a task file.
inline constexpr Rpy kToolDown{kPi, 0, 0};

/// The task file as far as it has been read.
struct Draft {
  Draft(const yaml::Context& context, const TaskReadOptions& read_options)
      : ctx(context), options(read_options) {}

  const yaml::Context& ctx;
  TaskReadOptions options;
  yaml::UnitScale scale;
  std::optional<RobotModel> robot;  ///< with the file's tool; set before every pose is read
  JointVector home = JointVector::Zero();
  std::map<std::string, Pose> frames;
  std::map<std::string, Target> poses;
  std::map<std::string, Pose> pose_frames;  ///< the frame each Cartesian named pose is in
  std::vector<ObjectSpec> objects;
  std::vector<Obstacle> obstacles;
  ToolGeometry tool_geometry;                              ///< the tool's solids (tool.geometry)
  std::map<std::string, std::vector<std::string>> groups;  ///< pattern name -> its objects
  std::optional<double> table_z;
  MotionSettings motion;
  CheckSettings checks;
  PlanningSettings planning;
  std::vector<PickPlaceTask> tasks;
  std::vector<Step> program;
};

/// A Cartesian pose as read: in the world, the frame it was written in (patterns and pallets
/// repeat along that frame's axes) and the IK branch it names.
struct ReadPose {
  Pose X_W = Pose::Identity();
  Pose X_WF = Pose::Identity();
  std::optional<Branch> branch;
};

/// A rows x columns x layers grid along the x, y, z axes of a frame.
struct Pattern {
  int rows = 1, columns = 1, layers = 1;
  Vector3 pitch = Vector3::Zero();  ///< m
  int count() const { return rows * columns * layers; }
  Vector3 offset(int row, int column, int layer) const {
    return {row * pitch.x(), column * pitch.y(), layer * pitch.z()};
  }
};

// task_read_robot.cpp
/// `robot` (a built-in name or a file) with `tool` on its flange.
Result<RobotModel> readRobot(const Draft& draft, const YAML::Node& root);

// task_read_poses.cpp: frames, named poses, home and move targets.
/// The one pose reader: {xyz, rpy} with the keys `form` allows, in the frame its `frame` key
/// names (when allowed), with its `branch` (when allowed).
Result<ReadPose> readPose(const Draft& draft, const YAML::Node& node, const std::string& field,
                          const yaml::PoseForm& form);
/// The name of a named pose, or a pose {xyz, rpy, frame[, branch]} with the tool down by
/// default: an object's `at`, a place pose.
Result<ReadPose> readCartesian(const Draft& draft, const YAML::Node& node, const std::string& field,
                               bool allow_branch);
/// A move target: a named pose, a list of joint values, {joints: [...]} or a Cartesian pose.
Result<Target> readTarget(const Draft& draft, const YAML::Node& node, const std::string& field);
Result<void> readFrames(Draft& draft, const YAML::Node& root);
Result<void> readNamedPoses(Draft& draft, const YAML::Node& root);
Result<void> readHome(Draft& draft, const YAML::Node& root);

// task_read_objects.cpp: objects, their patterns, the table.
Result<void> readObjects(Draft& draft, const YAML::Node& root);
Result<void> readTable(Draft& draft, const YAML::Node& root);
/// {rows, columns, layers, pitch: [x, y(, z)]}.
Result<Pattern> readPattern(const Draft& draft, const YAML::Node& node, const std::string& field);
/// An error unless `name` is an object of the file.
Result<void> requireObject(const Draft& draft, const YAML::Node& node, const std::string& field,
                           const std::string& name);

// task_read_obstacles.cpp: the fixed obstacles and the tool's solids.
/// `obstacles:` (after the objects: their names are taken).
Result<void> readObstacles(Draft& draft, const YAML::Node& root);
/// `tool.geometry`: boxes and cylinders in the flange frame, fingers with an `open` offset.
Result<ToolGeometry> readToolGeometry(const Draft& draft, const YAML::Node& node,
                                      const std::string& field);

// task_read_motion.cpp: motion settings (the file's, a task's, a move's) and the checks.
Result<void> readMotion(const Draft& draft, const YAML::Node& node, const std::string& field,
                        MotionSettings& motion);
Result<void> readJointMotion(const Draft& draft, const YAML::Node& node, const std::string& field,
                             JointMotion& joint);
Result<void> readLinearMotion(const Draft& draft, const YAML::Node& node, const std::string& field,
                              LinearMotion& linear);
Result<void> readChecks(Draft& draft, const YAML::Node& root);

// task_read_planning.cpp: routing of joint moves (`planning`).
Result<void> readPlanning(Draft& draft, const YAML::Node& root);

// task_read_tasks.cpp, task_pallet.cpp: the task form.
Result<void> readTasks(Draft& draft, const YAML::Node& tasks);
/// One task per pallet slot, bottom layer first, row by row, for the objects `picks` (one per
/// slot, in slot order); `name` is the task's own name or empty.
std::vector<PickPlaceTask> expandPallet(const PickPlaceTask& task,
                                        const std::vector<std::string>& picks,
                                        const ReadPose& place, const Pattern& pallet,
                                        const std::string& name);

// task_read_program.cpp: the explicit program form.
Result<void> readProgram(Draft& draft, const YAML::Node& program);

/// 'a', 'b', 'c' for messages.
std::string quoted(const std::vector<std::string>& names);

template <class Map>
std::vector<std::string> keysOf(const Map& map) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : map) keys.push_back(key);
  return keys;
}

}  // namespace pickplace::task_reader
