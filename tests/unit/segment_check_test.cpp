// The continuous line check's margins (collision/checker.hpp): each pair's own tolerance. A
// link resting 10 um into an obstacle, within the obstacle's 1 mm tolerance, is no contact; a
// line along which it stays so is free and needs no halving, while the table's 1 um tolerance
// still stops a line that sinks a part into the table.
#include <gtest/gtest.h>

#include <algorithm>

#include "pickplace/collision/arm_collision.hpp"
#include "pickplace/collision/checker.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/formats/robot_file.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"

namespace pickplace {
namespace {

RobotModel seed6r() {
  auto model = loadRobot("seed6r");
  if (!model) throw std::runtime_error(model.error().message);
  return std::move(model).value();
}

/// A ball of radius 20 mm beside the middle of the longest capsule of the arm at q, `into`
/// metres into it (negative: apart), on the side away from the base; which link it is.
Obstacle ballBeside(const RobotModel& robot, const JointVector& q, double into, int& link) {
  const ArmCollisionModel model(robot);
  ArmCollisionModel::Points p;
  model.points(linkFrames(robot, q), p);
  const ArmPiece* longest = nullptr;
  for (const ArmPiece& piece : model.pieces()) {
    if (piece.shape != ArmPiece::Shape::Capsule || piece.flange_end) continue;
    if (longest == nullptr || piece.length > longest->length) longest = &piece;
  }
  link = longest->link;
  const Vector3 a = p[static_cast<size_t>(longest->from)];
  const Vector3 b = p[static_cast<size_t>(longest->to)];
  const Vector3 mid = (a + b) / 2;
  // Perpendicular to the piece, in the plane of the piece and the vertical.
  const Vector3 along = (b - a).normalized();
  Vector3 out = Vector3::UnitZ() - along.z() * along;
  out.normalize();
  Obstacle ball;
  ball.name = "ball";
  ball.shape = Obstacle::Shape::Sphere;
  ball.radius = 0.020;
  ball.X_WO.translation() = mid + (longest->radius + ball.radius - into) * out;
  return ball;
}

TEST(LineMargin, APairWithinItsToleranceIsNoContactAndNeedsNoHalving) {
  const RobotModel robot = seed6r();
  const JointVector q0 = (JointVector() << 0, 60, -30, 0, 45, 0).finished() * kDegToRad;
  JointVector q1 = q0;
  q1[3] += 0.002;  // the wrist turns: the piece beside the ball stays where it is
  int link = -1;
  Cell cell;
  cell.obstacles.push_back(ballBeside(robot, q0, 10e-6, link));
  ASSERT_LE(link, 3);  // a piece joint 4 does not move
  const ArmCollisionChecker arm(robot, cell, ToolGeometry{},
                                {.table_tolerance = 1e-6, .object_tolerance = 0.001});
  ArmQuery query;
  ArmCheckResult at_q0;
  arm.check(linkFrames(robot, q0), query, at_q0);
  EXPECT_TRUE(at_q0.hits.empty());
  EXPECT_NEAR(at_q0.signed_clearance, -10e-6, 1e-9);
  EXPECT_NEAR(at_q0.contact_margin, 0.001 - 10e-6, 1e-9);
  EXPECT_NEAR(motionMargin(at_q0, arm.options(), query), 0.001 - 10e-6, 1e-9);
  const SegmentCheck line =
      checkSegment(arm, robot, query, Pose::Identity(), q0, q1, &at_q0, SegmentEnd::Checked);
  EXPECT_TRUE(line.free);
  EXPECT_LE(line.checks, 1);  // the end alone: the margin covers the motion
  // 1.01 mm into the ball: deeper than its tolerance, a hit.
  Cell deeper;
  deeper.obstacles.push_back(ballBeside(robot, q0, 1.01e-3, link));
  const ArmCollisionChecker deep(robot, deeper, ToolGeometry{},
                                 {.table_tolerance = 1e-6, .object_tolerance = 0.001});
  ArmCheckResult hit;
  deep.check(linkFrames(robot, q0), query, hit);
  ASSERT_EQ(hit.hits.size(), 1u);
  EXPECT_NEAR(hit.hits[0].penetration, 1.01e-3, 1e-9);
}

TEST(LineMargin, TheTablesToleranceStillBindsBesideAnObstacleWithinItsOwn) {
  const RobotModel robot = seed6r();
  // Reaching down: the wrist is the arm's lowest part.
  const JointVector q0 = (JointVector() << 0, 130, 0, 0, 45, 0).finished() * kDegToRad;
  int link = -1;
  Cell cell;
  cell.obstacles.push_back(ballBeside(robot, q0, 10e-6, link));
  // The table 0.3 mm below the arm's lowest point at q0.
  Cell probe_cell;
  probe_cell.table_z = -1.0;
  const ArmCollisionChecker probe(robot, probe_cell, ToolGeometry{},
                                  {.table_tolerance = 1e-6, .object_tolerance = 0.001});
  ArmCheckResult free_of_table;
  probe.check(linkFrames(robot, q0), ArmQuery{}, free_of_table);
  ASSERT_TRUE(free_of_table.hits.empty());
  ASSERT_GE(free_of_table.clearance_part.index, 4) << probe.partLabel(free_of_table.clearance_part);
  cell.table_z = -1.0 + free_of_table.clearance - 0.0003;
  const ArmCollisionChecker arm(robot, cell, ToolGeometry{},
                                {.table_tolerance = 1e-6, .object_tolerance = 0.001});
  // As a line check asks: bounds where they serve, a pair that cannot be the least unmeasured.
  ArmQuery query;
  query.distances_as_bounds = true;
  query.margin_only = true;
  ArmCheckResult at_q0;
  arm.check(linkFrames(robot, q0), query, at_q0);
  ASSERT_TRUE(at_q0.hits.empty());
  // The table's pair, 0.3 mm + 1 um, not the ball's 1 mm - 10 um.
  EXPECT_NEAR(at_q0.contact_margin, 0.0003 + 1e-6, 1e-9);
  // The wrist turned until it is 1 mm into the table (the ball's link stays where it is).
  JointVector q1 = q0;
  bool sunk = false;
  for (double step = 1e-3; step < 0.5 && !sunk; step += 1e-3) {
    for (const int joint : {4, 3}) {
      for (const double sign : {1.0, -1.0}) {
        q1 = q0;
        q1[joint] += sign * step;
        ArmCheckResult r;
        arm.check(linkFrames(robot, q1), query, r);
        sunk = r.signed_clearance < -0.001 && r.contact_margin < 0 &&
               std::all_of(r.hits.begin(), r.hits.end(),
                           [](const ArmHit& h) { return h.body.kind == CellBody::Kind::Table; });
        if (sunk) break;
      }
      if (sunk) break;
    }
  }
  ASSERT_TRUE(sunk);
  const SegmentCheck line =
      checkSegment(arm, robot, query, Pose::Identity(), q0, q1, &at_q0, SegmentEnd::Checked);
  EXPECT_FALSE(line.free);
  ASSERT_FALSE(line.at.hits.empty());
  EXPECT_EQ(line.at.hits[0].body.kind, CellBody::Kind::Table);
}

}  // namespace
}  // namespace pickplace
