// The general chain and URDF robots: DH models as chains (both FK paths agree), robots written
// as URDF by `robot export` and read back (FK and the closed form as from the DH file), and the
// committed fixtures in tests/data/urdf (fixed joints, a prismatic joint, a tree, a mimic joint,
// a ROS-style file with several tips and meshes that are not here).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/formats/robot_file.hpp"
#include "pickplace/formats/urdf_file.hpp"
#include "pickplace/kinematics/analytic_ik.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/kinematics/ik.hpp"
#include "test_helpers.hpp"

namespace pickplace {
namespace {

const std::string kData = std::string(PICKPLACE_SOURCE_DIR) + "/tests/data/urdf/";

double poseDistance(const Pose& a, const Pose& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

UrdfRobot loadFixture(const std::string& name, const std::string& tip = "") {
  UrdfOptions options;
  options.tip = tip;
  auto robot = loadUrdfFile(kData + name, options);
  if (!robot) throw std::runtime_error(robot.error().message);
  return std::move(*robot);
}

Error fixtureError(const std::string& name, const std::string& tip = "") {
  UrdfOptions options;
  options.tip = tip;
  auto robot = loadUrdfFile(kData + name, options);
  EXPECT_FALSE(robot.has_value()) << name << " loaded";
  return robot ? Error{} : robot.error();
}

/// The built-in robot written by robot export (URDF and limits side file) and read back.
RobotModel exportedAndReadBack(const RobotModel& dh) {
  UrdfOptions options;
  options.limits_yaml = robotLimitsYaml(dh);
  options.limits_source = "<limits>";
  auto robot = parseUrdf(robotToUrdf(dh), "<export of " + dh.name() + ">", options);
  if (!robot) throw std::runtime_error(robot.error().message);
  EXPECT_TRUE(robot->warnings.empty()) << robot->warnings.front();
  return robot->model;
}

/// Every built-in robot: the original three and the library of industrial arms.
const std::vector<std::string> kBuiltins = builtinRobotNames();

TEST(GeneralChain, DhModelsAsChainsGiveTheSameFkAndJacobian) {
  std::mt19937_64 rng(14);
  ASSERT_GE(kBuiltins.size(), 11u);
  for (const std::string& name : kBuiltins) {
    const RobotModel dh = test::robot(name);
    const RobotModel chain = *asGeneralChain(dh);
    ASSERT_TRUE(dh.hasDh());
    ASSERT_FALSE(chain.hasDh());
    for (int k = 0; k < test::caseCount(10000); ++k) {
      const JointVector q = test::randomConfiguration(dh, rng);
      const Pose expected = forwardKinematics(dh, q);
      EXPECT_LT(poseDistance(forwardKinematics(chain, q), expected), 1e-12) << name;
      EXPECT_LT(poseDistance(forwardKinematicsGeneral(dh, q), expected), 1e-12) << name;
      EXPECT_LT((jacobian(chain, q) - jacobian(dh, q)).cwiseAbs().maxCoeff(), 1e-12) << name;
      EXPECT_LT(poseDistance(linkFrames(chain, q).flange(), linkFrames(dh, q).flange()), 1e-12);
    }
  }
}

TEST(GeneralChain, ClosedFormIsFoundFromTheChainGeometry) {
  for (const char* name : {"seed6r", "puma560"}) {
    const RobotModel chain = *asGeneralChain(test::robot(name));
    const IkSolver solver(chain);
    EXPECT_TRUE(solver.isAnalytic()) << name << ": " << solver.whyNotAnalytic();
  }
}

TEST(UrdfExport, BuiltinRobotsReadBackWithTheSameFkAndLimits) {
  std::mt19937_64 rng(15);
  for (const std::string& name : kBuiltins) {
    const RobotModel dh = test::robot(name);
    const RobotModel urdf = exportedAndReadBack(dh);
    ASSERT_FALSE(urdf.hasDh());
    for (int i = 0; i < kDof; ++i) {
      const JointLimits &a = dh.limits(i), &b = urdf.limits(i);
      EXPECT_EQ(urdf.joint(i).name, dh.joint(i).name);
      EXPECT_NEAR(b.min, a.min, 1e-15);
      EXPECT_NEAR(b.max, a.max, 1e-15);
      EXPECT_NEAR(b.max_velocity, a.max_velocity, 1e-15);
      EXPECT_NEAR(b.max_acceleration, a.max_acceleration, 1e-13);
      EXPECT_NEAR(b.max_jerk, a.max_jerk, 1e-12);
    }
    double worst = 0;
    for (int k = 0; k < test::caseCount(10000); ++k) {
      const JointVector q = test::randomConfiguration(dh, rng);
      worst = std::max(worst, poseDistance(forwardKinematics(urdf, q), forwardKinematics(dh, q)));
    }
    EXPECT_LT(worst, 1e-12) << name;
  }
}

TEST(UrdfExport, OpwArmsFromUrdfGetTheSameClosedFormSolutions) {
  std::mt19937_64 rng(16);
  int closed_form_arms = 0;
  for (const std::string& name : kBuiltins) {
    const RobotModel dh = test::robot(name);
    const IkSolver from_dh(dh);
    if (!from_dh.isAnalytic()) continue;  // no closed form from the DH file either
    ++closed_form_arms;
    const RobotModel urdf = exportedAndReadBack(dh);
    const IkSolver from_urdf(urdf);
    ASSERT_TRUE(from_urdf.isAnalytic()) << name << ": " << from_urdf.whyNotAnalytic();
    int compared = 0;
    for (int k = 0; k < test::caseCount(5000); ++k) {
      const JointVector q = test::randomConfiguration(dh, rng);
      const Pose X = forwardKinematics(dh, q);
      const IkResult a = from_dh.solveAll(X, q), b = from_urdf.solveAll(X, q);
      ASSERT_EQ(a.solutions.size(), b.solutions.size()) << name;
      // The same solutions (the chain's DH rows may label the shoulder's sides the other way).
      // As configurations of the arm: a solution outside the limits, or one of more 2 pi
      // representatives than kMaxIkSolutions holds (the UR arms' +-360 deg joints), may be
      // listed as another representative, since the raw angles of the DH rows and of the
      // chain differ by the rows' offsets. Every other one is listed exactly so.
      for (const IkSolution& sa : a.solutions) {
        const bool exact = sa.within_limits && !a.diagnostics.truncated && !b.diagnostics.truncated;
        const bool found = std::any_of(b.solutions.begin(), b.solutions.end(), [&](auto& sb) {
          const JointVector d = sa.q - sb.q;
          const double gap = exact
                                 ? d.cwiseAbs().maxCoeff()
                                 : d.unaryExpr([](double x) { return std::remainder(x, 2 * kPi); })
                                       .cwiseAbs()
                                       .maxCoeff();
          return gap < 1e-9 && sa.within_limits == sb.within_limits;
        });
        EXPECT_TRUE(found) << name << " case " << k << (exact ? "" : " (modulo 2 pi)");
        ++compared;
      }
    }
    EXPECT_GT(compared, test::caseCount(5000) * 4) << name;  // most poses have 8
  }
  EXPECT_EQ(closed_form_arms, 11);  // every built-in has a closed form (robot list: opw or ur)
}

TEST(UrdfExport, DhYamlOfAUrdfChainReproducesIt) {
  std::mt19937_64 rng(17);
  const RobotModel urdf = loadFixture("arm_fixed.urdf").model;
  auto yaml = robotToDhYaml(urdf);
  ASSERT_TRUE(yaml.has_value()) << yaml.error().message;
  auto dh = parseRobotYaml(*yaml, "<dh export>");
  ASSERT_TRUE(dh.has_value()) << dh.error().message << "\n" << *yaml;
  for (int k = 0; k < 200; ++k) {
    const JointVector q = test::randomConfiguration(urdf, rng);
    EXPECT_LT(poseDistance(forwardKinematics(*dh, q), forwardKinematics(urdf, q)), 1e-9);
  }
  const auto prismatic = robotToDhYaml(loadFixture("prismatic.urdf").model);
  ASSERT_FALSE(prismatic.has_value());
  EXPECT_NE(prismatic.error().message.find("joint 3 (j3) is prismatic"), std::string::npos)
      << prismatic.error().message;
}

/// arm_fixed.urdf composed by hand from its elements: the independent FK.
Pose armFixedFk(const JointVector& q, bool prismatic_j3 = false) {
  const auto T = [](double x, double y, double z) { return Pose(Eigen::Translation3d(x, y, z)); };
  const auto R = [](const Vector3& axis, double angle) {
    return Pose(Eigen::AngleAxisd(angle, axis.normalized()));
  };
  const Vector3 X = Vector3::UnitX(), Y = Vector3::UnitY(), Z = Vector3::UnitZ();
  Pose out = T(0.1, 0.2, 0.05) * R(Z, 0.3);                                // world_to_base
  out = out * T(0, 0, 0.1) * R(Z, q[0]);                                   // j1
  out = out * T(0, 0.05, 0.1) * R(Y, q[1]);                                // j2
  out = out * T(0, 0, 0.3) * (prismatic_j3 ? T(0, 0, q[2]) : R(Y, q[2]));  // j3
  out = out * T(0.1, -0.05, 0.05) * R(X, q[3]);                            // j4
  out = out * T(0.15, 0, 0) * R(Y, q[4]);                                  // j5
  out = out * T(0.05, 0, 0) * R(X, q[5]);                                  // j6
  return out * T(0.02, 0, 0) * R(Y, kPi / 2);                              // flange_to_tool0
}

TEST(UrdfRead, FixedJointsAtBaseAndToolAreFoldedIn) {
  const UrdfRobot robot = loadFixture("arm_fixed.urdf");
  const RobotModel& model = robot.model;
  EXPECT_EQ(model.name(), "arm_fixed");
  EXPECT_EQ(model.spec().root_link, "world");
  EXPECT_EQ(model.spec().tip_link, "tool0");
  EXPECT_TRUE(model.baseFrame().isApprox(Pose::Identity()));
  EXPECT_TRUE(model.toolFrame().isApprox(Pose::Identity()));
  std::mt19937_64 rng(18);
  for (int k = 0; k < 1000; ++k) {
    const JointVector q = test::randomConfiguration(model, rng);
    EXPECT_LT(poseDistance(forwardKinematics(model, q), armFixedFk(q)), 1e-12);
  }
}

TEST(UrdfRead, LimitsFromTheUrdfAndTheSideFile) {
  const RobotModel model = loadFixture("arm_fixed.urdf").model;
  EXPECT_DOUBLE_EQ(model.limits(0).min, -3.1);
  EXPECT_DOUBLE_EQ(model.limits(1).max, 2.0);
  EXPECT_DOUBLE_EQ(model.limits(2).max_velocity, 2.5);
  EXPECT_NEAR(model.limits(0).max_acceleration, 400 * kDegToRad, 1e-12);  // defaults:
  EXPECT_NEAR(model.limits(4).max_jerk, 4000 * kDegToRad, 1e-12);
  // j6: continuous (+-2 pi), the side file's velocity, acceleration and jerk.
  EXPECT_DOUBLE_EQ(model.limits(5).min, -2 * kPi);
  EXPECT_DOUBLE_EQ(model.limits(5).max, 2 * kPi);
  EXPECT_NEAR(model.limits(5).max_velocity, 300 * kDegToRad, 1e-12);
  EXPECT_NEAR(model.limits(5).max_acceleration, 900 * kDegToRad, 1e-12);
  EXPECT_NEAR(model.limits(5).max_jerk, 9000 * kDegToRad, 1e-12);
}

TEST(UrdfRead, WithoutASideFileTheDefaultsAreWarned) {
  const UrdfRobot robot = loadFixture("ros_tips.urdf", "tool0");
  const auto warned = std::any_of(robot.warnings.begin(), robot.warnings.end(), [](auto& w) {
    return w.find("no acceleration or jerk limit for joints j1, j2, j3, j4, j5, j6") !=
           std::string::npos;
  });
  EXPECT_TRUE(warned);
  EXPECT_DOUBLE_EQ(robot.model.limits(0).max_acceleration, 3 * 2.0);  // 3 x velocity
  EXPECT_DOUBLE_EQ(robot.model.limits(0).max_jerk, 30 * 2.0);
}

TEST(UrdfRead, RosStyleFileLoadsWithWarningsOnly) {
  // gazebo, transmission, inertial elements, tips base, ee_link and tool0, missing meshes.
  const UrdfRobot robot = loadFixture("ros_tips.urdf");
  EXPECT_EQ(robot.model.spec().tip_link, "l6");
  const auto has = [&](const std::string& text) {
    return std::any_of(robot.warnings.begin(), robot.warnings.end(),
                       [&](auto& w) { return w.find(text) != std::string::npos; });
  };
  EXPECT_TRUE(has("several tips after joint 'j6' (ee_link, tool0)")) << robot.warnings.size();
  EXPECT_TRUE(has("2 mesh files not found"));
  const RobotModel tool0 = loadFixture("ros_tips.urdf", "tool0").model;
  const JointVector q = (JointVector() << 0.1, -0.2, 0.3, -0.4, 0.5, -0.6).finished();
  EXPECT_LT(poseDistance(forwardKinematics(tool0, q), armFixedFk(q)), 1e-12);
}

TEST(UrdfRead, OpwArmWrittenAsUrdfGetsTheClosedForm) {
  const RobotModel model = loadFixture("arm_fixed.urdf").model;
  const IkSolver solver(model);
  ASSERT_TRUE(solver.isAnalytic()) << solver.whyNotAnalytic();
  std::mt19937_64 rng(19);
  for (int k = 0; k < test::caseCount(2000); ++k) {
    const JointVector q = test::randomConfiguration(model, rng);
    const Pose X = forwardKinematics(model, q);
    const IkResult result = solver.solveAll(X, q);
    ASSERT_FALSE(result.empty());
    bool found = false;
    for (const IkSolution& s : result) {
      EXPECT_LT(poseDistance(forwardKinematics(model, s.q), X), 1e-9);
      found = found || (s.q - q).cwiseAbs().maxCoeff() < 1e-7;
    }
    EXPECT_TRUE(found) << "case " << k;
  }
}

TEST(UrdfRead, LinkGeometryAndMeshes) {
  const RobotModel model = loadFixture("arm_fixed.urdf").model;
  const auto& links = model.spec().links;
  const auto find = [&](const std::string& name) {
    return std::find_if(links.begin(), links.end(), [&](auto& l) { return l.name == name; });
  };
  auto base = find("base_link"), l2 = find("l2"), l3 = find("l3"), tool0 = find("tool0");
  ASSERT_NE(base, links.end());
  ASSERT_NE(tool0, links.end());
  EXPECT_EQ(base->frame, 0);
  ASSERT_EQ(base->visual.size(), 1u);
  EXPECT_EQ(base->visual[0].kind, LinkShape::Kind::Mesh);
  EXPECT_EQ(std::filesystem::path(base->visual[0].mesh_path),
            std::filesystem::weakly_canonical(kData + "meshes/tetra.stl"));
  EXPECT_DOUBLE_EQ(base->visual[0].scale.x(), 0.1);
  EXPECT_FLOAT_EQ(static_cast<float>(base->visual[0].rgba[2]), 0.55f);
  ASSERT_EQ(base->collision.size(), 1u);
  EXPECT_EQ(base->collision[0].kind, LinkShape::Kind::Cylinder);
  EXPECT_TRUE(l2->visual[0].mesh_path.empty());  // package:// not on this machine
  EXPECT_EQ(l3->frame, 3);
  EXPECT_EQ(l3->visual[0].kind, LinkShape::Kind::Box);
  EXPECT_EQ(l3->collision[0].kind, LinkShape::Kind::Sphere);
  EXPECT_EQ(tool0->frame, kDof);  // the tip is the flange
  EXPECT_TRUE(tool0->X_frame_link.isApprox(Pose::Identity(), 1e-12));
  EXPECT_EQ(find("l6")->frame, kDof);
}

TEST(UrdfRead, PrismaticJoint) {
  const RobotModel model = loadFixture("prismatic.urdf").model;
  ASSERT_TRUE(model.isPrismatic(2));
  EXPECT_DOUBLE_EQ(model.limits(2).min, 0.05);
  EXPECT_DOUBLE_EQ(model.home()[2], 0.05);  // 0 is outside its limits
  std::mt19937_64 rng(20);
  for (int k = 0; k < 500; ++k) {
    const JointVector q = test::randomConfiguration(model, rng);
    EXPECT_LT(poseDistance(forwardKinematics(model, q), armFixedFk(q, true)), 1e-12);
    // Jacobian column of the slide: d(position)/dq3 along its axis, no rotation.
    const Jacobian J = jacobian(model, q);
    JointVector dq = q;
    const double h = 1e-7;
    dq[2] += h;
    const Vector3 v =
        (forwardKinematics(model, dq).translation() - forwardKinematics(model, q).translation()) /
        h;
    EXPECT_LT((J.block<3, 1>(0, 2) - v).norm(), 1e-6);
    EXPECT_LT((J.block<3, 1>(3, 2).norm()), 1e-15);
  }
  const IkSolver solver(model);
  EXPECT_FALSE(solver.isAnalytic());
  EXPECT_NE(solver.whyNotAnalytic().find("joint 3 (j3) is prismatic"), std::string::npos)
      << solver.whyNotAnalytic();
}

TEST(UrdfRead, TreeIsRefusedNamingItsTipsAndReadWithTip) {
  const Error error = fixtureError("tree.urdf");
  EXPECT_EQ(error.kind, ErrorKind::BadInput);
  EXPECT_NE(error.message.find("tree.urdf: the URDF is a tree with several tips (camera, tool0)"),
            std::string::npos)
      << error.message;
  EXPECT_EQ(error.location.file, kData + "tree.urdf");
  const RobotModel model = loadFixture("tree.urdf", "tool0").model;
  const JointVector q = (JointVector() << 0.3, 0.2, -0.1, 0.4, -0.5, 0.6).finished();
  EXPECT_LT(poseDistance(forwardKinematics(model, q), armFixedFk(q)), 1e-12);
  // The mast's chain has one moving joint.
  const Error camera = fixtureError("tree.urdf", "camera");
  EXPECT_NE(camera.message.find("has 1 moving joint (mast_pan): pickplace plans for 6-DOF arms "
                                "and needs exactly 6"),
            std::string::npos)
      << camera.message;
}

TEST(UrdfRead, RefusalsNameTheFileAndTheElement) {
  const Error mimic = fixtureError("mimic.urdf");
  EXPECT_NE(mimic.message.find("mimic.urdf: joint 'j6': mimics joint 'j5'"), std::string::npos)
      << mimic.message;
  EXPECT_EQ(mimic.location.field, "joint 'j6'");
  const Error tip = fixtureError("arm_fixed.urdf", "l9");
  EXPECT_NE(tip.message.find("--tip l9: no such link (links: base_link, l1,"), std::string::npos)
      << tip.message;
  auto broken =
      parseUrdf("<robot name=\"x\"><joint name=\"j\" type=\"revolute\"/></robot>", "broken.urdf");
  ASSERT_FALSE(broken.has_value());
  EXPECT_NE(broken.error().message.find("broken.urdf: cannot read the URDF: "), std::string::npos);
  EXPECT_GT(broken.error().message.size(),
            std::string("broken.urdf: cannot read the URDF: ").size() + 5);
  auto not_xml = parseUrdf("robot: seed6r", "yaml.urdf");
  ASSERT_FALSE(not_xml.has_value());
  EXPECT_EQ(not_xml.error().location.file, "yaml.urdf");
  // A side file naming a joint the chain does not have.
  UrdfOptions options;
  options.limits_yaml = "joints:\n  j7: {max_jerk: 10}\n";
  options.limits_source = "arm.limits.yaml";
  auto typo = parseUrdf(robotToUrdf(test::robot("seed6r")), "arm.urdf", options);
  ASSERT_FALSE(typo.has_value());
  EXPECT_NE(typo.error().message.find("arm.limits.yaml:2:3: joints.j7: no joint 'j7'"),
            std::string::npos)
      << typo.error().message;
}

TEST(UrdfRead, ACycleOfLinksIsRefused) {
  // Found by fuzz_urdf: joint j2 makes l2 its own parent; the chain walk never ended.
  const Error error = fixtureError("cycle.urdf");
  EXPECT_NE(error.message.find("cycle.urdf: the links form a cycle through link "),
            std::string::npos)
      << error.message;
}

TEST(UrdfRead, TextThatIsNotUtf8IsRefusedBeforeTinyXmlReadsIt) {
  // Found by fuzz_urdf: TinyXML steps over a 3-byte lead (0xE3) at the end of the text and
  // reads past it. Such text is refused, naming the byte; valid multi-byte text still reads.
  const std::string text = "<robot name=\"x\"><link name=\"a\" iyz=\"\xe3\xe3\xe3\xe3";
  auto cut = parseUrdf(text, "cut.urdf");
  ASSERT_FALSE(cut.has_value());
  EXPECT_NE(cut.error().message.find("cut.urdf: is not UTF-8 text: a broken byte sequence at "
                                     "byte 36"),
            std::string::npos)
      << cut.error().message;
  std::string named = robotToUrdf(test::robot("seed6r"));
  named.insert(named.find("<robot") + 1, "!-- Stäubli, 6 axes ° --><");
  auto utf8 = parseUrdf(named, "utf8.urdf");
  EXPECT_TRUE(utf8.has_value()) << utf8.error().message;
}

TEST(UrdfRead, LoadRobotTakesUrdfFilesAndTheTip) {
  std::vector<std::string> warnings;
  auto model = loadRobot(kData + "ros_tips.urdf", {"tool0", {}, &warnings});
  ASSERT_TRUE(model.has_value()) << model.error().message;
  EXPECT_EQ(model->spec().tip_link, "tool0");
  EXPECT_FALSE(warnings.empty());
  auto yaml_with_tip = loadRobot("seed6r", {"tool0", {}, nullptr});
  EXPECT_FALSE(yaml_with_tip.has_value());
}

}  // namespace
}  // namespace pickplace
