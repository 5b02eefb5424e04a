// The arm's collision checker (collision/arm_collision.hpp, collision/checker.hpp) against FCL as
// the reference, on seeded random cells (a table, boxes, cylinders, spheres, a mesh, resting
// objects, a tool with fingers, a held object) and random configurations: every pair the
// checker's rules name is handed to FCL directly, without the checker's culling, its table
// shortcut or its bookkeeping, and the answers must agree: collide or not (a hit deeper than the
// tolerance), each hit's depth, and the least distance to the cell and of the arm to itself.
// 2 * 10^4 configurations by default, 10^6 with PICKPLACE_DEEP=1 (make test-deep).
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <tuple>

#include "pickplace/collision/arm_collision.hpp"
#include "pickplace/collision/checker.hpp"
#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/formats/urdf_file.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "test_helpers.hpp"

namespace pickplace {
namespace {

/// The answers agree within 20 um plus 0.5 % of the distance: FCL's GJK (libccd) answers a
/// distance between curved shapes only approximately at range (the same pair in two frames
/// differs by up to 0.13 % at 0.2 m, measured), and the table's reference is a 4 m block (the
/// checker's table is exact). FCL's EPA depths likewise.
constexpr double kDistanceTolerance = 2e-5;
constexpr double kRelativeTolerance = 5e-3;
double agreement(double distance) {
  return kDistanceTolerance + kRelativeTolerance * distance;
}
/// m: a pair whose depth lies this close to the hit tolerance may fall either side.
constexpr double kDepthBand = 1e-5;

int referenceCases() {
  const char* deep = std::getenv("PICKPLACE_DEEP");
  return deep != nullptr && std::string(deep) == "1" ? 1'000'000 : 20'000;
}

/// PICKPLACE_REFERENCE_FROM=N compares from case N on (to look at one case of the deep run).
int firstComparedCase() {
  const char* from = std::getenv("PICKPLACE_REFERENCE_FROM");
  return from != nullptr ? std::atoi(from) : 0;
}

fcl::Transform3d toFcl(const Pose& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = X.linear();
  T.translation() = X.translation();
  return T;
}

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

Pose randomPose(std::mt19937_64& rng, double reach) {
  Pose X = Pose::Identity();
  X.linear() =
      rotationFromRpy({uniform(rng, -kPi, kPi), uniform(rng, -kPi, kPi), uniform(rng, -kPi, kPi)});
  X.translation() = Vector3(uniform(rng, -reach, reach), uniform(rng, -reach, reach),
                            uniform(rng, -0.3 * reach, reach));
  return X;
}

/// A box as 12 triangles about its centre: the mesh obstacle.
TriangleMesh boxMesh(const Vector3& size) {
  TriangleMesh mesh;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(),
                               (i & 4 ? 0.5 : -0.5) * size.z());
  }
  mesh.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return mesh;
}

struct RandomCell {
  Cell cell;
  ToolGeometry tool;
};

RandomCell randomCell(std::mt19937_64& rng, double reach) {
  RandomCell out;
  if (uniform(rng, 0, 1) < 0.8) out.cell.table_z = uniform(rng, -0.3 * reach, 0.1 * reach);
  const int objects = static_cast<int>(uniform(rng, 0, 3.99));
  for (int i = 0; i < objects; ++i) {
    ObjectSpec o;
    o.name = "object " + std::to_string(i);
    o.size = Vector3(uniform(rng, 0.01, 0.1), uniform(rng, 0.01, 0.1), uniform(rng, 0.01, 0.1)) *
             reach / 0.5;
    o.X_WG = randomPose(rng, reach);
    out.cell.objects.push_back(o);
  }
  const int obstacles = static_cast<int>(uniform(rng, 1, 5.99));
  for (int i = 0; i < obstacles; ++i) {
    Obstacle o;
    o.name = "obstacle " + std::to_string(i);
    o.shape = static_cast<Obstacle::Shape>(static_cast<int>(uniform(rng, 0, 3.99)));
    o.size =
        Vector3(uniform(rng, 0.02, 0.3), uniform(rng, 0.02, 0.3), uniform(rng, 0.02, 0.3)) * reach;
    o.radius = uniform(rng, 0.02, 0.15) * reach;
    o.height = uniform(rng, 0.05, 0.4) * reach;
    if (o.shape == Obstacle::Shape::Mesh) o.mesh = boxMesh(o.size);
    o.X_WO = randomPose(rng, reach);
    out.cell.obstacles.push_back(o);
  }
  if (uniform(rng, 0, 1) < 0.7) {
    // A parallel gripper: a body and two fingers that open along y.
    const double s = reach * 0.05;
    ToolShape body{.name = "body", .shape = ToolShape::Shape::Box, .size = {s, 2 * s, s}};
    body.X_FS.translation() = Vector3(0, 0, -s / 2);
    ToolShape left{
        .name = "finger_left", .shape = ToolShape::Shape::Box, .size = {s / 2, s / 4, s}};
    left.X_FS.translation() = Vector3(0, s / 4, -1.5 * s);
    left.open_offset = Vector3(0, s / 2, 0);
    ToolShape right = left;
    right.name = "finger_right";
    right.X_FS.translation().y() = -s / 4;
    right.open_offset.y() = -s / 2;
    ToolShape pin{.name = "pin", .shape = ToolShape::Shape::Cylinder, .radius = s / 5, .height = s};
    pin.X_FS = randomPose(rng, s);
    out.tool.shapes = {body, left, right, pin};
  }
  return out;
}

/// The chain's length, DH or not: its frames' steps at zero, m.
double chainLength(const RobotModel& robot) {
  const LinkFrames zero = linkFrames(robot, JointVector::Zero());
  double reach = 0;
  for (size_t i = 0; i + 1 < zero.X_W.size(); ++i) {
    reach += (zero.X_W[i + 1].translation() - zero.X_W[i].translation()).norm();
  }
  return reach;
}

/// A query with the fingers anywhere between open and closed and, half the time when the cell
/// has objects, one of them held at the TCP (its grasp frame there, in `X_WG_held`).
ArmQuery randomGrip(std::mt19937_64& rng, const Cell& cell, const LinkFrames& frames,
                    Pose& X_WG_held) {
  ArmQuery query;
  query.gripper_closed = uniform(rng, 0, 1);
  if (!cell.objects.empty() && uniform(rng, 0, 1) < 0.5) {
    query.held = static_cast<int>(rng() % cell.objects.size());
    X_WG_held = frames.tcp();
    query.X_WG_held = &X_WG_held;
  }
  return query;
}

/// One side of a pair as FCL sees it.
struct Shape {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  fcl::Transform3d X = fcl::Transform3d::Identity();
  bool primitive = true;
};

Shape obstacleShape(const Obstacle& o) {
  Shape s;
  const Pose X_centre = obstacleCentre(o);
  s.X = toFcl(X_centre);
  switch (o.shape) {
    case Obstacle::Shape::Box:
      s.geometry = std::make_shared<fcl::Boxd>(o.size);
      break;
    case Obstacle::Shape::Cylinder:
      s.geometry = std::make_shared<fcl::Cylinderd>(o.radius, o.height);
      break;
    case Obstacle::Shape::Sphere:
      s.geometry = std::make_shared<fcl::Sphered>(o.radius);
      break;
    case Obstacle::Shape::Mesh: {
      auto mesh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      std::vector<fcl::Vector3d> points(o.mesh.vertices.begin(), o.mesh.vertices.end());
      std::vector<fcl::Triangle> triangles;
      for (const auto& t : o.mesh.triangles) {
        triangles.emplace_back(static_cast<size_t>(t[0]), static_cast<size_t>(t[1]),
                               static_cast<size_t>(t[2]));
      }
      mesh->beginModel();
      mesh->addSubModel(points, triangles);
      mesh->endModel();
      s.geometry = mesh;
      s.X = toFcl(o.X_WO);
      s.primitive = false;
      break;
    }
  }
  return s;
}

Shape objectShape(const ObjectSpec& o, const Pose& X_WG) {
  Pose X = X_WG;
  X.translation() = X_WG * Vector3(0, 0, o.size.z() / 2);  // z into the box from its top face
  return {std::make_shared<fcl::Boxd>(o.size), toFcl(X), true};
}

struct Pair {
  double distance = 0;   ///< 0 in contact
  double depth = 0;      ///< > 0 in contact
  bool unknown = false;  ///< FCL gave no answer (its EPA aborted): not compared
};

/// FCL's signed distance of a pair in contact (GJK + EPA). In the deep run each call is made in
/// a child process: FCL 0.7's EPA aborts the process on an assertion in rare near-degenerate
/// contacts (`gjk_libccd-inl.h:1327`, near case 115 000 of 10^6), and such a pair is then not
/// compared (`fcl_aborts`, at most 1 in 10^4 configurations). nullopt: it aborted.
std::optional<double> fclSignedDistance(const Shape& a, const Shape& b) {
  auto signedDistance = [&] {
    fcl::DistanceRequestd signed_request;
    signed_request.enable_signed_distance = true;
    signed_request.enable_nearest_points = true;
    fcl::DistanceResultd signed_result;
    return fcl::distance(a.geometry.get(), a.X, b.geometry.get(), b.X, signed_request,
                         signed_result);
  };
  if (referenceCases() <= 20'000) return signedDistance();
  int channel[2];
  if (pipe(channel) != 0) return signedDistance();
  const pid_t child = fork();
  if (child == 0) {
    close(channel[0]);
    const double d = signedDistance();
    const ssize_t written = write(channel[1], &d, sizeof d);
    _exit(written == static_cast<ssize_t>(sizeof d) ? 0 : 1);
  }
  close(channel[1]);
  double d = 0;
  const ssize_t got = child > 0 ? read(channel[0], &d, sizeof d) : -1;
  close(channel[0]);
  int status = 0;
  if (child > 0) waitpid(child, &status, 0);
  if (child < 0) return signedDistance();
  if (got != static_cast<ssize_t>(sizeof d) || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return std::nullopt;
  }
  return d;
}

/// The core of a capsule (its segment) or a sphere (its centre) as a box 1 nm thick, at its
/// pose, and its radius; nullopt for other shapes. Against a box both are polytopes, on which
/// FCL's GJK converges to the distance (on a capsule of 1 nm it stops up to 0.1 mm short at a
/// few mm, measured).
std::optional<std::pair<Shape, double>> coreOf(const Shape& s) {
  constexpr double kThin = 1e-9;
  if (const auto* c = dynamic_cast<const fcl::Capsuled*>(s.geometry.get())) {
    return std::pair{Shape{std::make_shared<fcl::Boxd>(kThin, kThin, c->lz), s.X, true}, c->radius};
  }
  if (const auto* c = dynamic_cast<const fcl::Sphered*>(s.geometry.get())) {
    return std::pair{Shape{std::make_shared<fcl::Boxd>(kThin, kThin, kThin), s.X, true}, c->radius};
  }
  return std::nullopt;
}

/// m: a core this far from a box is apart from it for sure.
constexpr double kCoreApart = 1e-6;

Pair measure(const Shape& a, const Shape& b) {
  // FCL's default GJK tolerance (1e-6) stops up to 3 % short on curved shapes near a box
  // (measured: 65 um at 2 mm); the reference asks for 1e-9.
  fcl::DistanceRequestd request;
  request.distance_tolerance = 1e-9;
  fcl::DistanceResultd result;
  Pair pair;
  pair.distance = fcl::distance(a.geometry.get(), a.X, b.geometry.get(), b.X, request, result);
  if (pair.distance >= 0) return pair;
  pair.distance = 0;
  // A capsule or a sphere against a box whose core is apart from the box: the depth is the
  // radius less the core's distance (the Minkowski sum), exactly, without FCL's EPA.
  for (const auto& [round, other] : {std::pair{&a, &b}, std::pair{&b, &a}}) {
    if (dynamic_cast<const fcl::Boxd*>(other->geometry.get()) == nullptr) continue;
    const auto core = coreOf(*round);
    if (!core) continue;
    fcl::DistanceResultd core_result;
    const double apart = fcl::distance(core->first.geometry.get(), core->first.X,
                                       other->geometry.get(), other->X, request, core_result);
    if (apart > kCoreApart) {
      pair.depth = std::max(0.0, core->second - apart);
      return pair;
    }
  }
  if (a.primitive && b.primitive) {
    const std::optional<double> signed_distance = fclSignedDistance(a, b);
    pair.unknown = !signed_distance;
    pair.depth = std::max(0.0, -signed_distance.value_or(0.0));
  } else {
    fcl::CollisionRequestd request_contacts(16, true);
    fcl::CollisionResultd contacts;
    fcl::collide(a.geometry.get(), a.X, b.geometry.get(), b.X, request_contacts, contacts);
    for (size_t c = 0; c < contacts.numContacts(); ++c) {
      pair.depth = std::max(pair.depth, contacts.getContact(c).penetration_depth);
    }
  }
  return pair;
}

/// A part against the table's block: FCL's distance apart; in contact, the depth is how far
/// the block must sink to clear the part (a half-space's least translation is along its
/// normal, and the block is 4 m wide under the part), found by halving with FCL's yes/no test:
/// no EPA for the most common contact of random configurations.
Pair measureAgainstTable(const Shape& part, const Shape& block) {
  fcl::DistanceRequestd request;
  request.distance_tolerance = 1e-9;
  fcl::DistanceResultd result;
  Pair pair;
  pair.distance =
      fcl::distance(part.geometry.get(), part.X, block.geometry.get(), block.X, request, result);
  if (pair.distance >= 0) return pair;
  pair.distance = 0;
  auto touches = [&](double sunk) {
    fcl::Transform3d X = block.X;
    X.translation().z() -= sunk;
    fcl::CollisionRequestd yes_no;
    fcl::CollisionResultd answer;
    return fcl::collide(part.geometry.get(), part.X, block.geometry.get(), X, yes_no, answer) > 0;
  };
  double lo = 0, hi = 2;  // m: the part is smaller than the block's half height
  for (int i = 0; i < 50 && hi - lo > 1e-10; ++i) {
    const double mid = (lo + hi) / 2;
    (touches(mid) ? lo : hi) = mid;
  }
  pair.depth = hi;
  return pair;
}

/// The farthest extent of an FCL primitive along the unit vector n; nullopt for a mesh.
std::optional<double> support(const Shape& s, const Vector3& n) {
  const Vector3 c = s.X.translation();
  const Vector3 local = s.X.linear().transpose() * n;
  if (const auto* b = dynamic_cast<const fcl::Boxd*>(s.geometry.get())) {
    return n.dot(c) + (b->side / 2).dot(local.cwiseAbs());
  }
  if (const auto* b = dynamic_cast<const fcl::Sphered*>(s.geometry.get())) {
    return n.dot(c) + b->radius;
  }
  if (const auto* b = dynamic_cast<const fcl::Capsuled*>(s.geometry.get())) {
    return n.dot(c) + b->lz / 2 * std::abs(local.z()) + b->radius;
  }
  if (const auto* b = dynamic_cast<const fcl::Cylinderd*>(s.geometry.get())) {
    return n.dot(c) + b->lz / 2 * std::abs(local.z()) +
           b->radius * std::sqrt(std::max(0.0, 1 - local.z() * local.z()));
  }
  return std::nullopt;
}

/// A second opinion on the depth of two overlapping primitives, for where FCL's EPA and the
/// checker differ: the least over 2 * 10^5 directions (a Fibonacci sphere), then refined about
/// the best, of how far one must move along it to clear the other. Never below the exact depth,
/// above it by the remaining angle squared times the sizes (well under 1 um after the
/// refinement). nullopt for a mesh.
std::optional<double> sampledDepth(const Shape& a, const Shape& b) {
  auto overlap = [&](const Vector3& n) -> std::optional<double> {
    const auto sa = support(a, n), sb = support(b, -n);
    if (!sa || !sb) return std::nullopt;
    return *sa + *sb;
  };
  double least = std::numeric_limits<double>::infinity();
  Vector3 best = Vector3::UnitZ();
  constexpr int kDirections = 200000;
  for (int i = 0; i < kDirections; ++i) {
    const double z = 1 - 2 * (i + 0.5) / kDirections, rho = std::sqrt(1 - z * z);
    const double phi = i * 2.399963229728653;
    const Vector3 n(rho * std::cos(phi), rho * std::sin(phi), z);
    const auto o = overlap(n);
    if (!o) return std::nullopt;
    if (*o < least) {
      least = *o;
      best = n;
    }
  }
  // Pattern search about the best direction, the step halved where no neighbour is better.
  const Vector3 u = best.unitOrthogonal();
  const Vector3 v = best.cross(u);
  Vector3 n = best;
  for (double step = 0.01; step > 1e-9;) {
    bool better = false;
    for (const Vector3& d : {Vector3(u), Vector3(-u), Vector3(v), Vector3(-v)}) {
      const Vector3 m = (n + step * d).normalized();
      const double o = *overlap(m);
      if (o < least) {
        least = o;
        n = m;
        better = true;
      }
    }
    if (!better) step /= 2;
  }
  return std::max(0.0, least);
}

/// The reference: every pair the rules of collision/arm_collision.hpp name, each measured by
/// FCL on its own.
struct Reference {
  std::set<std::tuple<int, int, int, int>> hits;       ///< part kind, index, body kind, index
  std::set<std::tuple<int, int, int, int>> ambiguous;  ///< depth within kDepthBand of tolerance
  std::map<std::tuple<int, int, int, int>, double> depth;
  double clearance = std::numeric_limits<double>::infinity();
  double self_clearance = std::numeric_limits<double>::infinity();
  bool table_measured = false;
  int fcl_aborts = 0;  ///< pairs whose depth FCL's EPA did not answer (it aborted)
  /// The two shapes of each pair in contact, for a second opinion where FCL and ours differ.
  std::map<std::tuple<int, int, int, int>, std::pair<Shape, Shape>> contact_shapes;
  /// The shapes of every pair of the arm against itself (a link's pieces each), likewise.
  std::vector<std::pair<std::tuple<int, int, int, int>, std::pair<Shape, Shape>>> self_shapes;
};

struct Part {
  ArmPart id;
  int link = 0;
  bool piece = false;
  bool flange_end = false;
  bool base_mount = false;
  Shape shape;
};

Reference reference(const RobotModel& robot, const ArmCollisionChecker& arm, const Cell& cell,
                    const ToolGeometry& tool, const LinkFrames& frames, int held,
                    const Pose& X_WG_held, double closed, const ArmCheckOptions& options) {
  const ArmCollisionModel& model = arm.model();
  ArmCollisionModel::Points p;
  model.points(frames, p);
  std::vector<Part> parts;
  for (const ArmPiece& piece : model.pieces()) {
    Part part;
    part.id = {ArmPart::Kind::Link, piece.link};
    part.link = piece.link;
    part.piece = true;
    part.flange_end = piece.flange_end;
    part.base_mount = piece.base_mount;
    const Vector3 a = p[static_cast<size_t>(piece.from)], b = p[static_cast<size_t>(piece.to)];
    // Any frame with z along the piece: the shapes are round about it.
    const Vector3 z = (b - a).normalized();
    const Vector3 x = (std::abs(z.x()) < 0.9 ? Vector3::UnitX() : Vector3::UnitY()).cross(z);
    Pose X = Pose::Identity();
    X.linear().col(0) = x.normalized();
    X.linear().col(1) = z.cross(x.normalized());
    X.linear().col(2) = z;
    X.translation() = (a + b) / 2;
    part.shape.X = toFcl(X);
    if (piece.shape == ArmPiece::Shape::Capsule) {
      part.shape.geometry = std::make_shared<fcl::Capsuled>(piece.radius, piece.length);
    } else {
      part.shape.geometry = std::make_shared<fcl::Cylinderd>(piece.radius, piece.length);
    }
    parts.push_back(part);
  }
  for (size_t s = 0; s < tool.shapes.size(); ++s) {
    const ToolShape& solid = tool.shapes[s];
    Part part;
    part.id = {ArmPart::Kind::Tool, static_cast<int>(s)};
    part.link = kDof;
    part.flange_end = true;
    part.shape.X = toFcl(frames.flange() * solid.at(closed));
    if (solid.shape == ToolShape::Shape::Box) {
      part.shape.geometry = std::make_shared<fcl::Boxd>(solid.size);
    } else {
      part.shape.geometry = std::make_shared<fcl::Cylinderd>(solid.radius, solid.height);
    }
    parts.push_back(part);
  }
  if (held >= 0) {
    Part part;
    part.id = {ArmPart::Kind::Held, held};
    part.link = kDof;
    part.flange_end = true;
    part.shape = objectShape(cell.objects[static_cast<size_t>(held)], X_WG_held);
    parts.push_back(part);
  }
  // The table as a block 4 m wide and deep under each part (a half-space to it; FCL's GJK
  // loses accuracy with the size of the box, so it is no larger).
  auto tableUnder = [&](const Shape& part) {
    Pose X = Pose::Identity();
    X.translation() =
        Vector3(part.X.translation().x(), part.X.translation().y(), *cell.table_z - 2);
    return Shape{std::make_shared<fcl::Boxd>(4, 4, 4), toFcl(X), true};
  };
  std::vector<Shape> obstacles;
  for (const Obstacle& o : cell.obstacles) obstacles.push_back(obstacleShape(o));

  Reference ref;
  auto add = [&](const Part& part, const CellBody& body, const Shape& other_shape,
                 double tolerance) {
    const Pair pair = body.kind == CellBody::Kind::Table
                          ? measureAgainstTable(part.shape, other_shape)
                          : measure(part.shape, other_shape);
    const auto key = std::make_tuple(static_cast<int>(part.id.kind), part.id.index,
                                     static_cast<int>(body.kind), body.index);
    if (pair.depth > 0) ref.contact_shapes.insert({key, {part.shape, other_shape}});
    if (pair.unknown) {  // in contact, FCL's depth lost: neither side of the tolerance is sure
      ref.ambiguous.insert(key);
      ++ref.fcl_aborts;
      return;
    }
    if (pair.depth > tolerance + kDepthBand) {
      ref.hits.insert(key);
      ref.depth[key] = std::max(ref.depth[key], pair.depth);
    } else if (pair.depth > tolerance - kDepthBand) {
      ref.ambiguous.insert(key);
    }
    // The table's distance is the checker's own (the lowest point, exact), which FCL's GJK
    // against a block answers only roughly: contact is compared there, not the distance.
    if (body.kind == CellBody::Kind::Table) {
      ref.table_measured = true;
      return;
    }
    // The held object's approach counts against the obstacles only (it rests on its support).
    if (part.id.kind == ArmPart::Kind::Held && body.kind != CellBody::Kind::Obstacle &&
        body.kind != CellBody::Kind::Link) {
      return;
    }
    if (body.kind == CellBody::Kind::Link)
      ref.self_shapes.push_back({key, {part.shape, other_shape}});
    double& clearance = body.kind == CellBody::Kind::Link ? ref.self_clearance : ref.clearance;
    clearance = std::min(clearance, pair.distance);
  };
  for (size_t k = 0; k < parts.size(); ++k) {
    const Part& part = parts[k];
    if (cell.table_z && !part.base_mount) {
      add(part, {CellBody::Kind::Table, -1}, tableUnder(part.shape), options.table_tolerance);
    }
    for (size_t j = 0; j < cell.objects.size(); ++j) {
      if (static_cast<int>(j) == held) continue;
      add(part, {CellBody::Kind::Object, static_cast<int>(j)},
          objectShape(cell.objects[j], cell.objects[j].X_WG), options.object_tolerance);
    }
    for (size_t j = 0; j < obstacles.size(); ++j) {
      add(part, {CellBody::Kind::Obstacle, static_cast<int>(j)}, obstacles[j],
          options.object_tolerance);
    }
    for (size_t j = 0; j < parts.size(); ++j) {
      const Part& other = parts[j];
      if (!other.piece || (part.piece && j >= k)) continue;
      if (!part.piece && other.flange_end) continue;
      if (!arm.selfPairChecked(part.link, other.link)) continue;
      add(part, {CellBody::Kind::Link, other.link}, other.shape, options.object_tolerance);
    }
  }
  (void)robot;
  return ref;
}

TEST(CollisionFclReference, AgreesWithFclOnRandomCellsAndConfigurations) {
  const std::vector<RobotModel> robots = {test::robot("seed6r"), test::robot("ur5"),
                                          test::robot("puma560")};
  std::mt19937_64 rng(20261223);
  const int cases = referenceCases();
  constexpr int kConfigurationsPerCell = 50;
  const ArmCheckOptions options{.table_tolerance = 1e-6, .object_tolerance = 0.001};
  int with_hits = 0, clean = 0, compared_depths = 0, fcl_aborts = 0, epa_overruled = 0;
  int fcl_distance_overruled = 0;
  // Mesh depths that differ: one per pair of a cell and FCL depth. A part the joints do not
  // move (the base's piece) meets a mesh alike at every configuration of its cell: in the deep
  // run one such pair, 1.0145 mm deep for FCL and within the 1 mm tolerance for ours, came 50
  // times, once per configuration.
  std::set<std::tuple<int, std::tuple<int, int, int, int>, double>> mesh_differences;
  for (int done = 0; done < cases;) {
    const RobotModel& robot = robots[static_cast<size_t>(done / kConfigurationsPerCell) % 3];
    double reach = 0;
    for (int i = 0; i < kDof; ++i) reach += std::abs(robot.dh(i).a) + std::abs(robot.dh(i).d);
    reach *= 0.7;
    const RandomCell random = randomCell(rng, reach);
    const ArmCollisionChecker arm(robot, random.cell, random.tool, options);
    for (int c = 0; c < kConfigurationsPerCell && done < cases; ++c, ++done) {
      const JointVector q = test::randomConfiguration(robot, rng);
      const LinkFrames frames = linkFrames(robot, q);
      ArmQuery query;
      query.gripper_closed = uniform(rng, 0, 1);
      Pose X_WG_held = Pose::Identity();
      if (!random.cell.objects.empty() && uniform(rng, 0, 1) < 0.5) {
        query.held = static_cast<int>(rng() % random.cell.objects.size());
        Pose X_TO = Pose::Identity();
        X_TO.translation() = Vector3(0, 0, uniform(rng, -0.01, 0.01));
        X_WG_held = frames.tcp() * X_TO;
        query.X_WG_held = &X_WG_held;
      }
      if (done < firstComparedCase()) continue;  // the same random draws, not compared
      const ArmCheckResult ours = arm.check(frames, query);
      const Reference ref = reference(robot, arm, random.cell, random.tool, frames, query.held,
                                      X_WG_held, query.gripper_closed, options);
      fcl_aborts += ref.fcl_aborts;
      std::set<std::tuple<int, int, int, int>> found;
      for (const ArmHit& hit : ours.hits) {
        const auto key = std::make_tuple(static_cast<int>(hit.part.kind), hit.part.index,
                                         static_cast<int>(hit.body.kind), hit.body.index);
        found.insert(key);
        if (ref.ambiguous.contains(key)) continue;
        ASSERT_TRUE(ref.hits.contains(key))
            << "case " << done << ": the checker finds " << arm.partLabel(hit.part) << " in "
            << arm.bodyLabel(hit.body) << " (" << hit.penetration << " m), FCL does not";
        // The table's depth is the checker's own (the lowest point, exact); FCL's EPA against a
        // block answers it only roughly: contact is compared there, depth elsewhere.
        if (hit.body.kind == CellBody::Kind::Table) continue;
        ++compared_depths;
        const double fcl_depth = ref.depth.at(key);
        if (std::abs(hit.penetration - fcl_depth) <= 2e-5 + 0.02 * fcl_depth) continue;  // EPA
        // Beyond EPA's usual 2 % (curved shapes, 1 in 10^5): the support functions decide.
        const auto& [shape_a, shape_b] = ref.contact_shapes.at(key);
        const std::optional<double> sampled = sampledDepth(shape_a, shape_b);
        if (!sampled) {
          // A mesh: both depths are FCL's deepest triangle contact (in two frames), not a least
          // translation, and there is no second opinion; counted, and rare.
          mesh_differences.insert({done / kConfigurationsPerCell, key, fcl_depth});
          continue;
        }
        EXPECT_NEAR(hit.penetration, *sampled, 1e-6 + 1e-3 * *sampled)
            << "case " << done << ": " << arm.partLabel(hit.part) << " in "
            << arm.bodyLabel(hit.body) << ": ours " << hit.penetration << " m, FCL's " << fcl_depth
            << " m, the support functions' " << *sampled << " m";
        ++epa_overruled;
      }
      for (const auto& key : ref.hits) {
        if (!found.contains(key) && std::get<2>(key) != static_cast<int>(CellBody::Kind::Table)) {
          // FCL's EPA puts the pair past the tolerance, ours not: the support functions decide.
          const auto& [shape_a, shape_b] = ref.contact_shapes.at(key);
          const std::optional<double> sampled = sampledDepth(shape_a, shape_b);
          if (sampled && *sampled <= options.object_tolerance + kDepthBand) {
            ++epa_overruled;
            continue;
          }
          // A mesh, within FCL's depth accuracy (2 %, as above) of the tolerance: counted.
          if (!sampled && ref.depth.at(key) <= 2e-5 + 1.02 * options.object_tolerance) {
            mesh_differences.insert({done / kConfigurationsPerCell, key, ref.depth.at(key)});
            continue;
          }
        }
        ASSERT_TRUE(found.contains(key))
            << "case " << done << ": FCL finds part " << std::get<0>(key) << "/" << std::get<1>(key)
            << " in body " << std::get<2>(key) << "/" << std::get<3>(key) << " ("
            << ref.depth.at(key) << " m), the checker does not";
      }
      (ref.hits.empty() ? clean : with_hits) += 1;
      // Distances: the least over the cell and over the arm itself.
      if (ref.table_measured) {
        // The least distance may be the table's: ours is at most FCL's over the other pairs.
        EXPECT_LE(ours.clearance, ref.clearance + agreement(ref.clearance)) << "case " << done;
      } else if (std::isinf(ref.clearance)) {
        EXPECT_TRUE(std::isinf(ours.clearance)) << "case " << done;
      } else {
        ASSERT_NEAR(ours.clearance, ref.clearance, agreement(ref.clearance))
            << "case " << done << ": " << arm.partLabel(ours.clearance_part) << " to "
            << arm.bodyLabel(ours.clearance_body);
      }
      if (std::isinf(ref.self_clearance)) {
        EXPECT_TRUE(std::isinf(ours.self_clearance)) << "case " << done;
      } else if (ours.self_clearance < ref.self_clearance - agreement(ref.self_clearance)) {
        // Ours in contact where FCL's distance puts every pair apart (FCL 0.7's distance of a
        // capsule against a cylinder, 1 case in 10^6: case 967544 of the deep run, 0.30 mm deep by
        // dense sampling of the capsule's axis against the exact point-to-cylinder distance, FCL
        // 0.06 mm apart): the support functions decide, and ours' depth must be theirs.
        const auto key =
            std::make_tuple(static_cast<int>(ours.self_part.kind), ours.self_part.index,
                            static_cast<int>(ours.self_body.kind), ours.self_body.index);
        double sampled = 0;
        for (const auto& [pair_key, shapes] : ref.self_shapes) {
          if (pair_key != key) continue;
          sampled = std::max(sampled, sampledDepth(shapes.first, shapes.second).value_or(0.0));
        }
        ASSERT_EQ(ours.self_clearance, 0) << "case " << done;
        ASSERT_GT(sampled, 1e-5) << "case " << done << ": " << arm.partLabel(ours.self_part)
                                 << " against " << arm.bodyLabel(ours.self_body) << ": ours "
                                 << -ours.self_signed_clearance << " m deep, FCL "
                                 << ref.self_clearance << " m apart";
        EXPECT_NEAR(-ours.self_signed_clearance, sampled, 1e-6 + 1e-3 * sampled) << "case " << done;
        ++fcl_distance_overruled;
      } else {
        ASSERT_NEAR(ours.self_clearance, ref.self_clearance, agreement(ref.self_clearance))
            << "case " << done;
      }
    }
  }
  // The cells are neither all clear nor all in contact: both answers were compared.
  const int compared = cases - std::min(cases, firstComparedCase());
  EXPECT_GT(with_hits, compared / 10);
  EXPECT_GT(clean, compared / 10);
  EXPECT_GT(compared_depths, compared / 10);
  RecordProperty("configurations", cases);
  RecordProperty("fcl_aborts", fcl_aborts);
  RecordProperty("epa_overruled", epa_overruled);
  EXPECT_LE(epa_overruled, cases / 10'000 + 1);  // rare, or the reference is not FCL's
  const int mesh_depth_differences = static_cast<int>(mesh_differences.size());
  RecordProperty("mesh_depth_differences", mesh_depth_differences);
  EXPECT_LE(mesh_depth_differences, cases / 100'000 + 1);
  EXPECT_LE(fcl_aborts, cases / 10'000 + 1);  // rare, or the reference is not FCL's
  RecordProperty("fcl_distance_overruled", fcl_distance_overruled);
  EXPECT_LE(fcl_distance_overruled, cases / 10'000 + 1);
}

/// The yes/no check (first_hit, bounds that decide contact, only hits kept; what
/// CollisionChecker::collides asks) says "touches" exactly where the full check finds a hit: on
/// random cells with tools, held objects and a URDF arm whose links have shapes of their own.
TEST(CollisionFclReference, AYesNoCheckAnswersAsTheFullCheck) {
  auto urdf = loadUrdfFile(std::string(PICKPLACE_SOURCE_DIR) + "/tests/data/urdf/arm_fixed.urdf");
  ASSERT_TRUE(urdf) << urdf.error().message;
  const std::vector<RobotModel> robots = {test::robot("seed6r"), test::robot("ur5"),
                                          test::robot("puma560"), urdf->model};
  std::mt19937_64 rng(20261224);
  constexpr int kConfigurationsPerCell = 50;
  const int cases = test::caseCount(40'000);
  int touching = 0;
  for (int done = 0; done < cases;) {
    const RobotModel& robot = robots[static_cast<size_t>(done / kConfigurationsPerCell) % 4];
    const double reach = chainLength(robot);
    const RandomCell random = randomCell(rng, 0.7 * reach);
    const ArmCollisionChecker arm(robot, random.cell, random.tool);
    for (int c = 0; c < kConfigurationsPerCell && done < cases; ++c, ++done) {
      const LinkFrames frames = linkFrames(robot, test::randomConfiguration(robot, rng));
      Pose X_WG_held = Pose::Identity();
      const ArmQuery full = randomGrip(rng, random.cell, frames, X_WG_held);
      ArmQuery yes_no = full;
      yes_no.distance_cutoff = 0;
      yes_no.first_hit = true;
      yes_no.distances_as_bounds = true;
      const ArmCheckResult all = arm.check(frames, full);
      const ArmCheckResult first = arm.check(frames, yes_no);
      ASSERT_EQ(first.hits.empty(), all.hits.empty())
          << "case " << done << " (" << robot.name() << "): the full check finds "
          << all.hits.size() << " hits";
      ASSERT_LE(first.hits.size(), all.hits.size());
      if (!all.hits.empty()) ++touching;
    }
  }
  // Both answers were compared often.
  EXPECT_GT(touching, cases / 10);
  EXPECT_LT(touching, cases - cases / 10);
}

/// The checks that measure only what can be the least (ArmQuery::distances_as_bounds: the
/// planner's pass over a plan; with hit_depths_as_bounds the router's clearance, which takes
/// the nearest pairs first) answer as the check that measures every pair: the same hits, the
/// same least distances up to the cutoff; the router's may bound a hit's depth from below, and
/// with contact_sign_only (its clearance as CollisionChecker::checkClearance asks) a contact may
/// come out as touching and a pair apart by no plane found as well (at most 1 in 1000).
TEST(CollisionFclReference, ALeastDistanceCheckAnswersAsTheExactCheck) {
  auto urdf = loadUrdfFile(std::string(PICKPLACE_SOURCE_DIR) + "/tests/data/urdf/arm_fixed.urdf");
  ASSERT_TRUE(urdf) << urdf.error().message;
  const std::vector<RobotModel> robots = {test::robot("seed6r"), test::robot("ur5"),
                                          test::robot("puma560"), urdf->model};
  std::mt19937_64 rng(1225);
  constexpr int kConfigurationsPerCell = 25;
  const int cases = test::caseCount(50'000);
  const double inf = std::numeric_limits<double>::infinity();
  int touching = 0, near_cutoff = 0, many_objects = 0, apart = 0, sign_touching_apart = 0;
  using HitKey = std::tuple<int, int, int, int>;
  auto hitKeys = [](const ArmCheckResult& r) {
    std::map<HitKey, double> keys;
    for (const ArmHit& h : r.hits) {
      keys[{static_cast<int>(h.part.kind), h.part.index, static_cast<int>(h.body.kind),
            h.body.index}] = h.penetration;
    }
    return keys;
  };
  for (int done = 0; done < cases;) {
    const RobotModel& robot = robots[static_cast<size_t>(done / kConfigurationsPerCell) % 4];
    const double reach = chainLength(robot);
    RandomCell random = randomCell(rng, 0.7 * reach);
    // Every other cell a crowd of small boxes (the broad phase's sweep, many pairs near).
    if ((done / kConfigurationsPerCell) % 2 == 1) {
      ++many_objects;
      for (int i = 0; i < 16; ++i) {
        ObjectSpec o;
        o.name = "box " + std::to_string(i);
        o.size = Vector3::Constant(0.04 * reach);
        o.X_WG = randomPose(rng, 0.5 * reach);
        random.cell.objects.push_back(o);
      }
    }
    const ArmCollisionChecker arm(robot, random.cell, random.tool);
    for (int c = 0; c < kConfigurationsPerCell && done < cases; ++c, ++done) {
      const LinkFrames frames = linkFrames(robot, test::randomConfiguration(robot, rng));
      Pose X_WG_held = Pose::Identity();
      ArmQuery exact = randomGrip(rng, random.cell, frames, X_WG_held);
      const double cutoffs[] = {0.0, 0.02 * reach, 0.3 * reach, inf};
      exact.distance_cutoff = cutoffs[rng() % 4];
      ArmQuery bounds = exact;
      bounds.distances_as_bounds = true;
      ArmQuery router = bounds;
      router.hit_depths_as_bounds = true;
      ArmQuery sign_query = router;  // CollisionChecker::checkClearance's
      sign_query.contact_sign_only = true;
      JointVector lever;
      sign_query.lever_arms = &lever;
      const ArmCheckResult all = arm.check(frames, exact);
      const ArmCheckResult least = arm.check(frames, bounds);
      const ArmCheckResult clearance = arm.check(frames, router);
      const ArmCheckResult sign = arm.check(frames, sign_query);
      const double cut = exact.distance_cutoff;
      auto within = [&](double d) { return std::min(d, cut); };
      SCOPED_TRACE(::testing::Message()
                   << "case " << done << " (" << robot.name() << "), cutoff " << cut);
      // The planner's: the hits in the same order with the same depths, the least distances
      // and their pairs.
      ASSERT_EQ(least.hits.size(), all.hits.size());
      for (size_t h = 0; h < all.hits.size(); ++h) {
        EXPECT_EQ(least.hits[h].part, all.hits[h].part);
        EXPECT_EQ(least.hits[h].body, all.hits[h].body);
        EXPECT_EQ(least.hits[h].penetration, all.hits[h].penetration);
      }
      ASSERT_EQ(within(least.clearance), within(all.clearance));
      EXPECT_EQ(within(least.signed_clearance), within(all.signed_clearance));
      EXPECT_EQ(within(least.contact_margin), within(all.contact_margin));
      EXPECT_EQ(within(least.self_clearance), within(all.self_clearance));
      EXPECT_EQ(within(least.self_signed_clearance), within(all.self_signed_clearance));
      if (all.clearance <= cut) {
        EXPECT_EQ(least.clearance_part, all.clearance_part);
        EXPECT_EQ(least.clearance_body, all.clearance_body);
      }
      // The router's: the same pairs in contact, each no deeper than it is; apart, the same
      // least distances.
      const std::map<HitKey, double> hits = hitKeys(all), bounded = hitKeys(clearance);
      ASSERT_EQ(bounded.size(), hits.size());
      for (const auto& [key, depth] : hits) {
        ASSERT_TRUE(bounded.count(key)) << "a hit the router's check misses";
        // FCL's EPA, the exact check's depth, may fall short of the true one (the band of
        // ConvexPair.BoundsAndContactAnswersKeepTheDecision).
        EXPECT_LE(bounded.at(key), depth + 5e-5 + 5e-3 * depth);
      }
      ASSERT_EQ(within(clearance.clearance), within(all.clearance));
      EXPECT_EQ(within(clearance.self_clearance), within(all.self_clearance));
      if (all.hits.empty()) {
        EXPECT_EQ(within(clearance.signed_clearance), within(all.signed_clearance));
        EXPECT_EQ(within(clearance.contact_margin), within(all.contact_margin));
      }
      // With contact_sign_only: in contact exactly where the exact check is (a hit may come out
      // as touching, distance 0), apart no farther than it and, but for a pair no plane was
      // found for (answered touching, counted), as far within FCL's band.
      const double sign_least = std::min(sign.clearance, sign.self_clearance);
      const double all_least = std::min(all.clearance, all.self_clearance);
      if (!all.hits.empty()) {
        EXPECT_TRUE(!sign.hits.empty() || sign_least <= 0) << "a contact the sign misses";
      } else if (all_least > 0) {
        EXPECT_TRUE(sign.hits.empty());
        EXPECT_LE(within(sign_least), within(all_least) + 1e-9);
        if (sign_least <= 0) {
          ++sign_touching_apart;
        } else {
          EXPECT_GE(within(sign_least), within(all_least) - 5e-5 - 5e-3 * within(all_least));
        }
      }
      for (int i = 0; i < kDof; ++i) EXPECT_TRUE(std::isfinite(lever[i]) && lever[i] >= 0);
      if (!all.hits.empty()) ++touching;
      if (all_least > 0) ++apart;
      if (all.clearance > 0 && all.clearance <= cut && std::isfinite(cut)) ++near_cutoff;
    }
  }
  // Contacts, clean configurations and least distances inside a finite cutoff were compared.
  std::cout << "touching " << touching << " of " << cases << ", apart within a finite cutoff "
            << near_cutoff << ", crowded cells " << many_objects << "; apart " << apart
            << ", of them touching by the sign " << sign_touching_apart << "\n";
  EXPECT_LT(sign_touching_apart, apart / 1000 + 1);
  EXPECT_GT(touching, cases / 10);
  EXPECT_LT(touching, cases - cases / 10);
  EXPECT_GT(near_cutoff, cases / 20);
}

/// With a cutoff the checker measures less, never answers differently on contact: the hits are
/// the same and a clearance under the cutoff is exact.
TEST(CollisionFclReference, CutoffKeepsHitsAndNearDistances) {
  const RobotModel robot = test::robot("seed6r");
  std::mt19937_64 rng(7);
  for (int cell_index = 0; cell_index < test::caseCount(200); ++cell_index) {
    const RandomCell random = randomCell(rng, 0.35);
    const ArmCollisionChecker arm(robot, random.cell, random.tool);
    for (int c = 0; c < 20; ++c) {
      const LinkFrames frames = linkFrames(robot, test::randomConfiguration(robot, rng));
      const ArmCheckResult all = arm.check(frames);
      ArmQuery near;
      near.distance_cutoff = 0.02;
      const ArmCheckResult cut = arm.check(frames, near);
      ASSERT_EQ(all.hits.size(), cut.hits.size());
      if (all.clearance <= 0.02) {
        EXPECT_DOUBLE_EQ(cut.clearance, all.clearance);
      }
      if (all.self_clearance <= 0.02) {
        EXPECT_DOUBLE_EQ(cut.self_clearance, all.self_clearance);
      }
    }
  }
}

/// The continuous line check never passes a line on which a dense sampling finds a contact, and
/// its bound holds: no point of the chain moves farther than displacementBound.
TEST(CollisionFclReference, SegmentCheckMissesNoContactADenseSamplingFinds) {
  const RobotModel robot = test::robot("seed6r");
  std::mt19937_64 rng(11);
  int blocked = 0, free_lines = 0;
  for (int cell_index = 0; cell_index < test::caseCount(400); ++cell_index) {
    const RandomCell random = randomCell(rng, 0.35);
    const CollisionChecker checker(robot, random.cell, random.tool);
    const JointVector q0 = test::randomConfiguration(robot, rng);
    const JointVector q1 = q0 + 0.3 * (test::randomConfiguration(robot, rng) - q0);
    const double bound = checker.displacementBound(q0, q1);
    const ArmCollisionModel& model = checker.arm().model();
    ArmCollisionModel::Points p0;
    model.points(linkFrames(robot, q0), p0);
    bool dense_hit = false;
    constexpr int kSamples = 400;
    for (int k = 0; k <= kSamples; ++k) {
      const JointVector q = q0 + (q1 - q0) * (static_cast<double>(k) / kSamples);
      ArmCollisionModel::Points p;
      model.points(linkFrames(robot, q), p);
      for (size_t i = 0; i < p.size(); ++i) ASSERT_LE((p[i] - p0[i]).norm(), bound + 1e-12);
      if (checker.collides(q)) dense_hit = true;
    }
    const bool free = checker.segmentFree(q0, q1);
    if (dense_hit) {
      EXPECT_FALSE(free) << "cell " << cell_index << ": a sample in contact on a free line";
    }
    (free ? free_lines : blocked) += 1;
  }
  EXPECT_GT(blocked, 0);
  EXPECT_GT(free_lines, 0);
}

}  // namespace
}  // namespace pickplace
