// A 1 kHz control loop that replans a jerk-limited move every cycle from where the arm is, and
// moves its target while the arm moves (docs/motion.md, "Motion from any state"). Prints the
// state every 100 ms; exits non-zero when a cycle breaks a joint limit or the goal is missed.
#include <cmath>
#include <cstdio>

#include "pickplace/formats/robot_file.hpp"
#include "pickplace/motion/state_move.hpp"

int main() {
  using namespace pickplace;
  auto robot = loadRobot("seed6r");
  if (!robot) {
    std::fprintf(stderr, "%s\n", robot.error().message.c_str());
    return 1;
  }
  const RobotModel& model = *robot;
  constexpr double kCycle = 1e-3;  // s

  StateMoveRequest request;
  request.from.q = model.home();
  request.to.q << 1.0, -0.5, 0.5, 0.66, -0.9, 1.5;  // rad, to arrive at rest
  JointState now = request.from;
  int bad = 0;
  for (int cycle = 0; cycle <= 3000; ++cycle) {
    if (cycle == 400) request.to.q[0] = -1.0;  // the target moves while the arm does
    if (cycle == 900) request.to.q[5] = 0.5;
    request.from = now;
    auto move = planStateMove(model, request);
    if (!move) {
      std::fprintf(stderr, "cycle %d: %s\n", cycle, move.error().message.c_str());
      return 1;
    }
    move->at(kCycle, now);  // the state to command in this cycle
    for (int i = 0; i < kDof; ++i) {
      const JointLimits& l = model.limits(i);
      constexpr double tol = 1 + 1e-9;
      if (std::abs(now.qd[i]) > l.max_velocity * tol ||
          std::abs(now.qdd[i]) > l.max_acceleration * tol ||
          std::abs(now.qddd[i]) > l.max_jerk * tol || now.q[i] < l.min || now.q[i] > l.max) {
        std::fprintf(stderr, "cycle %d: joint %d outside its limits\n", cycle, i + 1);
        ++bad;
      }
    }
    if (cycle % 100 == 0)
      std::printf("t %.1f s  q1 %+.4f rad  qd1 %+.4f rad/s  q6 %+.4f rad  remaining %.3f s\n",
                  cycle * kCycle, now.q[0], now.qd[0], now.q[5], move->duration);
  }
  const double miss = (now.q - request.to.q).cwiseAbs().maxCoeff();
  std::printf("final error %.3g rad, %d limit violations\n", miss, bad);
  return miss < 1e-9 && bad == 0 ? 0 : 1;
}
