#pragma once
// Limits on the shape of every document read: task and robot files (YAML or JSON) and the
// studio's request bodies. A file past them is refused with ErrorKind::Limit (the studio answers
// 413) before anything walks it, so a small text cannot make a reader recurse or allocate
// without bound (a YAML alias bomb expands 9^9 times in 427 bytes). docs/task-file.md.
#include <cstddef>

namespace pickplace {

/// Mappings and lists inside each other, at most (a task file needs 6).
inline constexpr std::size_t kMaxDocumentDepth = 64;
/// Values (scalars, mappings and lists) in one document, at most, an alias counted again each
/// time it is used. A task file of 200 000 values is about 2 MB of YAML.
inline constexpr std::size_t kMaxDocumentNodes = 200'000;

/// Caps on what a task file asks for, each refused with an error naming the field: objects in
/// one file (patterns and pallets expanded), the seconds of one wait step, the seconds the
/// gripper takes to close or open. The planner caps the samples of a whole plan
/// (kMaxPlanSamples, program/planner.hpp).
inline constexpr std::size_t kMaxTaskObjects = 1000;
inline constexpr double kMaxWaitSeconds = 3600;
inline constexpr double kMaxGripperSeconds = 60;

}  // namespace pickplace
