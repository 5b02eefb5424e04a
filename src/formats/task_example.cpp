// The commented task file `pickplace new` writes to start from (docs/task-file.md has the
// schema; tests/cli/plan.sh checks that it plans).
#include "pickplace/formats/task_file.hpp"

namespace pickplace {
namespace {

constexpr std::string_view kExampleTask =
    R"(# A pickplace task file. Full schema: docs/task-file.md.
# Plan it:      pickplace plan THIS.yaml --json plan.json --csv plan.csv
# Simulate it:  pickplace simulate THIS.yaml --json run.json

robot: seed6r                             # a built-in robot (pickplace robot list) or a robot file
units: {length: mm, angle: deg}           # every length and angle below (the default)
tool: {xyz: [0, 0, 0], rpy: [0, 0, 0]}    # TCP in the flange frame, e.g. xyz: [0, 0, 40]
home: [0, 0, 0, 0, 0, 0]                  # joints; the cycle starts and ends here

# table: {z: -20}                         # table top; default: the bottom of the lowest object

# Work-object frames: poses can be written in them (frame: NAME).
# frames:
#   tray: {xyz: [0, 150, 0], rpy: [0, 0, 0]}

# Named poses: joints, or a TCP pose (tool down unless rpy says otherwise).
# poses:
#   ready: {joints: [0, 0, 0, 0, 0, 0]}
#   above_tray: {xyz: [0, 0, 60], frame: tray}

objects:                                  # boxes; `at` is the grasp frame: the centre of the
  - name: cube                            # top face, z pointing down into the object
    size: [20, 20, 20]
    at: {xyz: [170, 0, 0], rpy: [180, 0, 0]}
    # pattern: {rows: 2, columns: 2, pitch: [30, 30]}   # cube1..cube4 instead of one cube

tasks:                                    # each task: PTP above, LIN down, grip, LIN up,
  - pick: cube                            #            PTP above the place, LIN down, release,
    place: {xyz: [0, 170, 0], rpy: [180, 0, 0]}   #    LIN up; home at the start and the end
    approach: 50                          # back along the tool z axis, at pick and place
    # place: {on: other_cube}             # stack on another object instead
    # pallet: {rows: 2, columns: 2, layers: 1, pitch: [30, 30]}   # one task per slot
    # via: [ready]                        # joint moves between pick and place

# Or, instead of tasks, an explicit program:
# program:
#   - movej: {xyz: [170, 0, 50]}
#   - movel: {xyz: [170, 0, 0]}
#     speed: 50
#   - grip: cube
#   - movel: {xyz: [170, 0, 50]}
#   - movej: home
#   - wait: 0.5

motion:
  joint:   {profile: lspb, speed: 0.5}    # cubic|quintic|lspb|scurve; fraction of joint limits
  linear:  {profile: lspb, speed: 100}    # lspb|scurve; TCP speed, length unit per second
  gripper: {close: 0.5, open: 0.5}        # seconds
  dt: 0.001                               # sample time [s]
)";

}  // namespace

std::string_view exampleTaskYaml() {
  return kExampleTask;
}

}  // namespace pickplace
