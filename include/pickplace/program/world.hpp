#pragma once
// The objects of a cell where they are now: which one the TCP can grip, and what a released
// object rests on. The gripper timeline (program/gripper_timeline.hpp) applies the attach rule
// with it; the simulator asks it what supports what.
#include <optional>
#include <string>
#include <vector>

#include "pickplace/program/task.hpp"

namespace pickplace {

/// What an object at rest stands on.
struct Support {
  enum class Kind : std::uint8_t { Table, Object, None };
  Kind kind = Kind::None;
  int object = -1;  ///< Object: the index of the object below
  /// None: how far the bottom is above the highest surface below it [m] (negative: inside it),
  /// or NaN when the object is tilted.
  double gap = 0;
  bool tilted = false;  ///< None: the object's bottom is not level
};

class World {
 public:
  World(std::vector<ObjectSpec> objects, const CheckSettings& checks,
        std::optional<double> table_z = std::nullopt);

  int size() const { return static_cast<int>(objects_.size()); }
  const ObjectSpec& object(int i) const { return objects_[static_cast<size_t>(i)]; }
  const Pose& pose(int i) const { return poses_[static_cast<size_t>(i)]; }
  void setPose(int i, const Pose& X_WG) { poses_[static_cast<size_t>(i)] = X_WG; }
  int find(const std::string& name) const;

  /// Distance from the TCP to an object's grasp frame [m] and the angle between tool z and
  /// grasp z [rad].
  double distance(int i, const Pose& X_WT) const;
  double angle(int i, const Pose& X_WT) const;
  /// Whether the TCP can grip object i: its grasp frame within checks.attach_distance of the
  /// TCP and its z within checks.attach_angle of tool z.
  bool canAttach(int i, const Pose& X_WT) const;
  /// The object the TCP can grip (canAttach), the nearest if several; -1 when there is none.
  /// `held` is skipped.
  int objectAtTcp(const Pose& X_WT, int held = -1) const;
  /// The object nearest to the TCP (any distance), -1 without objects.
  int nearestObject(const Pose& X_WT, int held = -1) const;
  /// What object i rests on at its current pose (`held` does not count as a support).
  Support supportOf(int i, int held = -1) const;
  /// Objects resting on object i.
  std::vector<int> objectsOn(int i, int held = -1) const;

 private:
  bool level(int i) const;
  std::vector<ObjectSpec> objects_;
  std::vector<Pose> poses_;
  CheckSettings checks_;
  std::optional<double> table_z_;
};

}  // namespace pickplace
