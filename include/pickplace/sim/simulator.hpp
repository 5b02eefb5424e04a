#pragma once
// Plan -> Run: the kinematic simulator. Steps through a plan at dt (and every stage boundary):
// joints, TCP, gripper, objects. What the gripper holds comes from the plan's gripper timeline
// (program/gripper_timeline.hpp: attached when the gripper has closed with the TCP at the
// object's grasp frame, within checks.attach_distance and attach_angle): the held object moves
// rigidly with the tool until the gripper opens. A grip with nothing there is a violation (the
// run fails);
// a release that leaves the object unsupported (neither on the table nor on another object's
// top face) is a warning; stacking is normal use. Collisions are checked on every step: the
// TCP or the held object below the table top, the held object overlapping a resting object,
// the TCP inside a resting object.
#include <string>
#include <vector>

#include "pickplace/program/planner.hpp"

namespace pickplace {

struct SimEvent {
  enum class Kind : std::uint8_t {
    Start,      ///< the run begins
    Close,      ///< the gripper starts to close
    Attach,     ///< an object is attached to the tool
    Open,       ///< the gripper starts to open
    Release,    ///< the held object is let go, resting on `on`
    Warning,    ///< e.g. an object released unsupported
    Violation,  ///< the run fails: a grip with nothing there, a collision
    End,        ///< the run ends
  };
  double t = 0;  ///< s
  Kind kind = Kind::Start;
  std::string object;   ///< the object concerned, may be empty
  std::string message;  ///< a sentence for people
  int stage = 0;        ///< index into Plan::stages
  /// A collision: the arm's part in contact ("link 5 (j5)", "the held object 'cube'"), the
  /// deepest penetration [m] and the last step still in contact [s] (`t` is the first).
  std::string part;
  double depth = 0;
  double contact_to = 0;
};

/// "start" | "close" | "attach" | "open" | "release" | "warning" | "violation" | "end".
std::string_view simEventName(SimEvent::Kind kind);

struct RunSample {
  double t = 0;
  JointVector q = JointVector::Zero();
  Pose X_WT = Pose::Identity();
  double gripper = 0;  ///< 0 open .. 1 closed
  int held = -1;       ///< index of the held object, -1 for none
  int stage = 0;
};

struct ObjectResult {
  std::string name;
  Vector3 size = Vector3::Zero();
  Pose initial_pose = Pose::Identity();  ///< grasp frame in the world at the start
  Pose final_pose = Pose::Identity();    ///< grasp frame in the world at the end
  /// "table", the name of the object below, "held" or "" (unsupported).
  std::string resting_on;
};

/// The closest any arm link came to the table or an object over the run (the pairs the
/// collision check measures: not the flange end and the object it grips or holds).
struct ArmClearance {
  /// m; 0 in contact; infinity when there is nothing to hit (no table, no objects).
  double distance = std::numeric_limits<double>::infinity();
  std::string link;      ///< "link 5 (j5)"
  std::string obstacle;  ///< "table" or the object's name
  double t = 0;          ///< s
  int stage = 0;
};

struct Run {
  double dt = 0.001;
  std::vector<RunSample> samples;  ///< empty when SimOptions::record_samples is false
  std::vector<ObjectResult> objects;
  std::vector<SimEvent> events;      ///< in time order, violations and warnings included
  std::vector<SimEvent> violations;  ///< the failures again, for a quick look
  int warnings = 0;
  ArmClearance arm_clearance;
  bool ok() const { return violations.empty(); }
};

struct SimOptions {
  double dt = 0;  ///< step [s]; 0 = the plan's dt
  bool record_samples = true;
};

/// @pre plan as planProgram returns it: the gripper acts as plan.gripper_timeline says (one
/// action per plan.events entry).
Run simulate(const Plan& plan, const SimOptions& options = {});

}  // namespace pickplace
