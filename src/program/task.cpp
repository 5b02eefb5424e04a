#include "pickplace/program/task.hpp"

namespace pickplace {

std::string_view stageKindName(StageKind kind) {
  switch (kind) {
    case StageKind::Ptp:
      return "ptp";
    case StageKind::Lin:
      return "lin";
    case StageKind::Grip:
      return "grip";
    case StageKind::Release:
      return "release";
    case StageKind::Wait:
      return "wait";
  }
  return "wait";
}

Target Target::joints(const JointVector& q, std::string description) {
  Target t;
  t.kind = Kind::Joints;
  t.q = q;
  t.description = std::move(description);
  return t;
}

Target Target::pose(const Pose& X_WT, std::string description) {
  Target t;
  t.kind = Kind::Cartesian;
  t.X_WT = X_WT;
  t.description = std::move(description);
  return t;
}

const ObjectSpec* TaskFile::findObject(std::string_view name) const {
  for (const auto& object : objects) {
    if (object.name == name) return &object;
  }
  return nullptr;
}

Cell cellOf(const TaskFile& task) {
  return Cell{task.table_z, task.objects, task.obstacles};
}

}  // namespace pickplace
