// A URDF's collision elements in the arm's collision model (collision/link_collision_shapes.hpp):
// which links they cover, meshes as their vertices' box, and the checker using them instead of
// the capsules of those links.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <random>
#include <sstream>

#include "pickplace/collision/arm_collision.hpp"
#include "pickplace/collision/link_collision_shapes.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/formats/urdf_file.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "test_helpers.hpp"

namespace pickplace {
namespace {

const std::string kData = std::string(PICKPLACE_SOURCE_DIR) + "/tests/data/urdf/";

std::string fixtureText(const std::string& name) {
  std::ifstream in(kData + name);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

RobotModel armFixed() {
  auto robot = loadUrdfFile(kData + "arm_fixed.urdf");
  if (!robot) throw std::runtime_error(robot.error().message);
  return robot->model;
}

TEST(UrdfCollision, PrimitivesCoverTheirLinksAMissingMeshKeepsTheCapsules) {
  const LinkCollisionShapes shapes = linkCollisionShapes(armFixed());
  // base_link: a cylinder; l2: a package:// mesh that is not here; l3: a sphere.
  EXPECT_TRUE(shapes.covered[0]);
  EXPECT_FALSE(shapes.covered[2]);
  EXPECT_TRUE(shapes.covered[3]);
  ASSERT_EQ(shapes.shapes.size(), 2u);
  EXPECT_EQ(shapes.shapes[0].kind, LinkCollisionShape::Kind::Cylinder);
  EXPECT_DOUBLE_EQ(shapes.shapes[0].radius, 0.06);
  EXPECT_EQ(shapes.shapes[1].kind, LinkCollisionShape::Kind::Sphere);
  EXPECT_TRUE(shapes.shapes[1].X_frame_shape.translation().isApprox(Vector3(0.05, 0, 0)));
  ASSERT_EQ(shapes.warnings.size(), 1u);
  EXPECT_NE(shapes.warnings[0].find("link 'l2': collision mesh "
                                    "package://fixture_description/meshes/collision/upper_arm.stl "
                                    "is not on this machine"),
            std::string::npos)
      << shapes.warnings[0];
  EXPECT_TRUE(linkCollisionShapes(test::robot("seed6r")).shapes.empty());
}

TEST(UrdfCollision, AMeshIsTheBoxAroundItsScaledVertices) {
  std::string text = fixtureText("arm_fixed.urdf");
  const std::string missing = "package://fixture_description/meshes/collision/upper_arm.stl\"";
  const auto at = text.find(missing);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, missing.size(), "meshes/tetra.stl\" scale=\"0.1 0.2 0.1\"");
  auto robot = parseUrdf(text, kData + "arm_fixed.urdf");
  ASSERT_TRUE(robot.has_value()) << robot.error().message;
  const LinkCollisionShapes shapes = linkCollisionShapes(robot->model);
  EXPECT_TRUE(shapes.covered[2]);
  EXPECT_TRUE(shapes.warnings.empty());
  const auto l2 = std::find_if(shapes.shapes.begin(), shapes.shapes.end(),
                               [](const LinkCollisionShape& s) { return s.link == 2; });
  ASSERT_NE(l2, shapes.shapes.end());
  EXPECT_EQ(l2->kind, LinkCollisionShape::Kind::Box);  // tetra.stl spans the unit cube's corner
  EXPECT_TRUE(l2->size.isApprox(Vector3(0.1, 0.2, 0.1), 1e-12)) << l2->size.transpose();
  EXPECT_TRUE(l2->X_frame_shape.translation().isApprox(Vector3(0.05, 0.1, 0.05), 1e-12));
}

TEST(UrdfCollision, TheCheckerUsesTheShapesOfTheLinksTheyCover) {
  const RobotModel model = armFixed();
  const LinkFrames frames = linkFrames(model, JointVector::Zero());
  // l3's collision sphere (r 40 mm at x 50 mm of frame 3) 5 mm into a box below it; the capsule
  // of link 3 does not reach down there (link 2's, ending at frame 3's origin, may touch it).
  const Vector3 centre = frames.X_W[3] * Vector3(0.05, 0, 0);
  ObjectSpec box;
  box.name = "below";
  box.size = Vector3(0.04, 0.04, 0.02);
  box.X_WG = Pose(Eigen::Translation3d(centre - Vector3(0, 0, 0.035))) *
             Pose(Eigen::AngleAxisd(kPi, Vector3::UnitX()));  // z down into the box
  const auto link3 = [](const ArmCheckResult& result) {
    return std::find_if(result.hits.begin(), result.hits.end(),
                        [](const ArmHit& hit) { return hit.link == 3; });
  };
  const ArmCheckResult with_shapes = ArmCollisionChecker(model, std::nullopt, {box}).check(frames);
  const auto hit = link3(with_shapes);
  ASSERT_NE(hit, with_shapes.hits.end());
  EXPECT_EQ(hit->object, 0);
  EXPECT_NEAR(hit->penetration, 0.005, 1e-4);

  RobotSpec spec = model.spec();
  for (LinkGeometry& link : spec.links) link.collision.clear();
  const RobotModel capsules = *RobotModel::create(spec);
  const ArmCheckResult without = ArmCollisionChecker(capsules, std::nullopt, {box}).check(frames);
  EXPECT_EQ(link3(without), without.hits.end());
}

// Checkers keep their parts' constant fields in per-thread storage while the same checker asks
// again: two of different models asked in turn (URDF shapes on one, tool solids on the other)
// must answer each configuration as each answers it alone.
TEST(UrdfCollision, TwoCheckersInTurnAnswerAsEachAlone) {
  const RobotModel urdf = armFixed();
  const RobotModel seed6r = test::robot("seed6r");
  Cell cell;
  cell.table_z = -0.05;
  ObjectSpec box;
  box.name = "box";
  box.size = Vector3(0.08, 0.08, 0.1);
  box.X_WG = Pose(Eigen::Translation3d(0.2, 0.1, 0.05)) *
             Pose(Eigen::AngleAxisd(kPi, Vector3::UnitX()));  // z down into the box
  cell.objects = {box};
  ToolGeometry tool;
  ToolShape body{.name = "body", .shape = ToolShape::Shape::Box, .size = {0.03, 0.06, 0.03}};
  body.X_FS.translation() = Vector3(0, 0, 0.015);
  ToolShape finger{.name = "finger", .shape = ToolShape::Shape::Box, .size = {0.01, 0.01, 0.04}};
  finger.X_FS.translation() = Vector3(0, 0.01, 0.05);
  finger.open_offset = Vector3(0, 0.02, 0);
  ToolShape pin{
      .name = "pin", .shape = ToolShape::Shape::Cylinder, .radius = 0.005, .height = 0.05};
  pin.X_FS.translation() = Vector3(0.02, 0, 0.04);
  tool.shapes = {body, finger, pin};
  const ArmCollisionChecker with_shapes(urdf, cell, {});
  const ArmCollisionChecker with_tool(seed6r, cell, tool);

  std::mt19937_64 rng(61);
  constexpr size_t kConfigurations = 300;
  std::vector<JointVector> q_urdf, q_seed6r;
  for (size_t n = 0; n < kConfigurations; ++n) {
    q_urdf.push_back(test::randomConfiguration(urdf, rng));
    q_seed6r.push_back(test::randomConfiguration(seed6r, rng));
  }
  const auto ask = [](const ArmCollisionChecker& checker, const RobotModel& model,
                      const JointVector& q, size_t n) {
    ArmQuery query;
    query.gripper_closed = static_cast<double>(n % 2);  // the fingers' poses change with it
    return checker.check(linkFrames(model, q), query);
  };
  std::vector<ArmCheckResult> alone_urdf, alone_seed6r;
  for (size_t n = 0; n < kConfigurations; ++n)
    alone_urdf.push_back(ask(with_shapes, urdf, q_urdf[n], n));
  for (size_t n = 0; n < kConfigurations; ++n)
    alone_seed6r.push_back(ask(with_tool, seed6r, q_seed6r[n], n));

  const auto expectSame = [](const ArmCheckResult& turn, const ArmCheckResult& alone, size_t n) {
    ASSERT_EQ(turn.hits.size(), alone.hits.size()) << "configuration " << n;
    for (size_t h = 0; h < turn.hits.size(); ++h) {
      EXPECT_TRUE(turn.hits[h].part == alone.hits[h].part &&
                  turn.hits[h].body == alone.hits[h].body)
          << "configuration " << n << ", hit " << h;
      EXPECT_EQ(turn.hits[h].penetration, alone.hits[h].penetration) << "configuration " << n;
    }
    EXPECT_EQ(turn.clearance, alone.clearance) << "configuration " << n;
    EXPECT_EQ(turn.self_clearance, alone.self_clearance) << "configuration " << n;
    EXPECT_EQ(turn.signed_clearance, alone.signed_clearance) << "configuration " << n;
    EXPECT_EQ(turn.self_signed_clearance, alone.self_signed_clearance) << "configuration " << n;
  };
  size_t hits_urdf = 0, hits_seed6r = 0;
  for (size_t n = 0; n < kConfigurations; ++n) {
    expectSame(ask(with_shapes, urdf, q_urdf[n], n), alone_urdf[n], n);
    expectSame(ask(with_tool, seed6r, q_seed6r[n], n), alone_seed6r[n], n);
    hits_urdf += !alone_urdf[n].hits.empty();
    hits_seed6r += !alone_seed6r[n].hits.empty();
  }
  // Both answer "collides" and "free" in the set, so a mixed-up part would show.
  EXPECT_GT(hits_urdf, 10u);
  EXPECT_LT(hits_urdf, kConfigurations - 10);
  EXPECT_GT(hits_seed6r, 10u);
  EXPECT_LT(hits_seed6r, kConfigurations - 10);
}

}  // namespace
}  // namespace pickplace
