#include "pickplace/collision/arm_collision.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "pickplace/collision/link_collision_shapes.hpp"

namespace pickplace {
namespace {

constexpr double kMinPieceLength = 1e-6;  // m: shorter pieces are dropped

/// A rotation whose z axis is the unit vector n (Duff et al., "Building an orthonormal basis,
/// revisited", JCGT 2017): no branch on a reference axis, no normalisation.
Rotation basisWithZ(const Vector3& n) {
  const double sign = std::copysign(1.0, n.z());
  const double a = -1.0 / (sign + n.z());
  const double b = n.x() * n.y() * a;
  Rotation R;
  R.col(0) << 1.0 + sign * n.x() * n.x() * a, sign * b, -sign * n.x();
  R.col(1) << b, sign + n.y() * n.y() * a, -n.y();
  R.col(2) = n;
  return R;
}

/// The depth of a shape in contact with the table's half-space (fcl::collide's deepest contact).
double tableDepth(const fcl::CollisionGeometryd& shape, const fcl::Transform3d& X_WS,
                  const fcl::Halfspaced& table) {
  const fcl::CollisionRequestd contact_request(1, true);
  fcl::CollisionResultd contact;
  fcl::collide(&shape, X_WS, &table, fcl::Transform3d::Identity(), contact_request, contact);
  double depth = 0;
  for (size_t c = 0; c < contact.numContacts(); ++c) {
    depth = std::max(depth, contact.getContact(c).penetration_depth);
  }
  return depth;
}

/// FCL's distance between a shape and a box, and in contact (negative) the depth by the signed
/// distance, GJK + EPA: ~70 us, paid only on pairs in contact. {distance, 0} or {0, depth}.
std::pair<double, double> boxDistance(const fcl::CollisionGeometryd& shape,
                                      const fcl::Transform3d& X_WS, const fcl::Boxd& box,
                                      const fcl::Transform3d& X_WO) {
  const fcl::DistanceRequestd distance_request;  // unsigned: negative when they intersect
  fcl::DistanceResultd distance_result;
  const double distance =
      fcl::distance(&shape, X_WS, &box, X_WO, distance_request, distance_result);
  if (distance >= 0) return {distance, 0.0};
  fcl::DistanceRequestd depth_request;  // signed: GJK + EPA, the least translation
  depth_request.enable_signed_distance = true;
  depth_request.enable_nearest_points = true;
  fcl::DistanceResultd signed_result;
  return {0.0, -fcl::distance(&shape, X_WS, &box, X_WO, depth_request, signed_result)};
}

/// A URDF collision shape as FCL geometry.
std::unique_ptr<fcl::CollisionGeometryd> fclShape(const LinkCollisionShape& s) {
  switch (s.kind) {
    case LinkCollisionShape::Kind::Box:
      return std::make_unique<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
    case LinkCollisionShape::Kind::Cylinder:
      return std::make_unique<fcl::Cylinderd>(s.radius, s.length);
    case LinkCollisionShape::Kind::Sphere:
      break;
  }
  return std::make_unique<fcl::Sphered>(s.radius);
}

/// The lowest point's height of a URDF shape placed at X_WS, m (exact for all three kinds).
double lowestZ(const LinkCollisionShape& s, const Pose& X_WS) {
  const Vector3 zc = X_WS.linear().row(2).transpose();  // world z in the shape's axes
  switch (s.kind) {
    case LinkCollisionShape::Kind::Box:
      return X_WS.translation().z() - 0.5 * s.size.dot(zc.cwiseAbs());
    case LinkCollisionShape::Kind::Cylinder:
      return X_WS.translation().z() - 0.5 * s.length * std::abs(zc.z()) -
             s.radius * std::sqrt(std::max(0.0, 1 - zc.z() * zc.z()));
    case LinkCollisionShape::Kind::Sphere:
      break;
  }
  return X_WS.translation().z() - s.radius;
}

/// The radius of a ball around a URDF shape's centre that holds it, m.
double boundingRadius(const LinkCollisionShape& s) {
  switch (s.kind) {
    case LinkCollisionShape::Kind::Box:
      return 0.5 * s.size.norm();
    case LinkCollisionShape::Kind::Cylinder:
      return std::hypot(s.radius, 0.5 * s.length);
    case LinkCollisionShape::Kind::Sphere:
      break;
  }
  return s.radius;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The model

double ArmCollisionModel::defaultLinkRadius(const RobotModel& robot) {
  const double reach = robot.chainLength();
  return 0.03 * std::max(reach, 0.1);  // web/src/scene.js: reach * 0.03, reach >= 0.1 m
}

ArmCollisionModel::ArmCollisionModel(const RobotModel& robot)
    : modified_(robot.convention() == DhConvention::Modified), general_(!robot.hasDh()) {
  const double fallback = defaultLinkRadius(robot);
  for (int k = 1; k <= kDof; ++k) {
    const double r = robot.joint(k - 1).link_radius;
    link_radius_[static_cast<size_t>(k)] = r > 0 ? r : fallback;
    link_names_[static_cast<size_t>(k)] = robot.joint(k - 1).name;
    d_[static_cast<size_t>(k - 1)] = robot.dh(k - 1).d;
  }
  link_radius_[0] = link_radius_[1];
  link_names_[0] = "base";
  const double tool_radius =
      robot.joint(kDof - 1).link_radius > 0 ? robot.joint(kDof - 1).link_radius : 0.6 * fallback;

  auto add = [&](int link, int from, double length, bool base_mount, double radius) {
    if (length < kMinPieceLength) return;
    ArmPiece piece;
    piece.link = link;
    piece.from = from;
    piece.to = from + 1;
    piece.radius = radius;
    piece.length = length;
    piece.base_mount = base_mount;
    piece.shape = base_mount ? ArmPiece::Shape::Cylinder : ArmPiece::Shape::Capsule;
    pieces_.push_back(piece);
  };
  for (int row = 1; general_ && row <= kDof; ++row) {
    // General chain: joint frame row - 1 to joint row's origin, rigid in link row - 1; then, for
    // the last joint, its origin to the flange (X_6F), rigid in link 6. A prismatic joint's
    // stroke has no piece.
    const int corner = 2 * row - 1;
    const int link = row - 1;
    add(link, corner - 1, robot.chainJoint(row - 1).origin.translation().norm(), link == 0,
        linkRadius(link));
    if (row == kDof) {
      add(row, corner, robot.flangeInLastJoint().translation().norm(), false, linkRadius(row));
    }
  }
  for (int row = 1; !general_ && row <= kDof; ++row) {
    const DhRow& dh = robot.dh(row - 1);
    // Modified: row i is a_{i-1} along x_{i-1}, then d_i along z_i, rigid in link i - 1.
    // Standard: row i is d_i along z_{i-1} (joint i's axis), then a_i along x_i: link i.
    const int link = modified_ ? row - 1 : row;
    const double first = modified_ ? std::abs(dh.a) : std::abs(dh.d);
    const double second = modified_ ? std::abs(dh.d) : std::abs(dh.a);
    const int corner = 2 * row - 1;
    // The pieces that never move: link 0, and standard row 1's d along joint 1's axis.
    add(link, corner - 1, first, link == 0 || (!modified_ && row == 1), linkRadius(link));
    add(link, corner, second, link == 0, linkRadius(link));
  }
  add(kDof, 2 * kDof, robot.toolFrame().translation().norm(), false, tool_radius);
  if (!pieces_.empty()) {
    // The flange end: the last piece (flat at the TCP) and, with a tool, the piece into the
    // flange as well.
    ArmPiece& last = pieces_.back();
    last.shape = ArmPiece::Shape::Cylinder;
    last.flange_end = true;
    if (last.to == kPoints - 1 && last.from == 2 * kDof && pieces_.size() >= 2) {
      pieces_[pieces_.size() - 2].flange_end = true;
    }
  }
}

std::string ArmCollisionModel::linkLabel(int link) const {
  return fmt::format("link {} ({})", link, link_names_[static_cast<size_t>(link)]);
}

void ArmCollisionModel::points(const LinkFrames& frames, Points& out) const {
  out[0] = frames.X_W[0].translation();
  for (size_t i = 1; general_ && i <= static_cast<size_t>(kDof); ++i) {
    out[2 * i - 1] = frames.axis_point[i - 1];  // joint i's origin, rigid in link i - 1
    out[2 * i] = frames.X_W[i].translation();
  }
  for (size_t i = 1; !general_ && i <= static_cast<size_t>(kDof); ++i) {
    const Vector3 origin = frames.X_W[i].translation();
    const double d = d_[i - 1];
    out[2 * i - 1] =
        modified_
            ? Vector3(origin - d * frames.X_W[i].linear().col(2))
            : Vector3(frames.X_W[i - 1].translation() + d * frames.X_W[i - 1].linear().col(2));
    out[2 * i] = origin;
  }
  out[kPoints - 1] = frames.tcp().translation();
}

// ---------------------------------------------------------------------------------------------
// The checker

struct ArmCollisionChecker::Impl {
  struct Obstacle {
    fcl::Boxd box;
    Vector3 half;
    Pose X_WC;  ///< the box centre in the world
    double size_z = 0;
  };

  Impl(const RobotModel& robot, std::optional<double> table_z,
       const std::vector<ObjectSpec>& objects, ArmCheckOptions check_options)
      : model(robot),
        options(check_options),
        table(table_z),
        halfspace(fcl::Vector3d(0, 0, 1), table_z.value_or(0)) {
    for (const ArmPiece& piece : model.pieces()) {
      if (piece.shape == ArmPiece::Shape::Capsule) {
        shapes.push_back(std::make_unique<fcl::Capsuled>(piece.radius, piece.length));
      } else {
        shapes.push_back(std::make_unique<fcl::Cylinderd>(piece.radius, piece.length));
      }
    }
    link_shapes = linkCollisionShapes(robot);
    for (const LinkCollisionShape& shape : link_shapes.shapes)
      link_geometry.push_back(fclShape(shape));
    for (const ObjectSpec& o : objects) {
      Obstacle obstacle{fcl::Boxd(o.size.x(), o.size.y(), o.size.z()), o.size / 2, Pose::Identity(),
                        o.size.z()};
      obstacles.push_back(obstacle);
      setPose(obstacles.size() - 1, o.X_WG);
    }
  }

  void setPose(size_t i, const Pose& X_WG) {
    Obstacle& o = obstacles[i];
    o.X_WC = X_WG;
    o.X_WC.translation() = X_WG * Vector3(0, 0, o.size_z / 2);
  }

  ArmCollisionModel model;
  ArmCheckOptions options;
  std::optional<double> table;
  std::vector<std::unique_ptr<fcl::CollisionGeometryd>> shapes;
  /// A URDF's collision shapes, which replace the capsules of the links they cover.
  LinkCollisionShapes link_shapes;
  std::vector<std::unique_ptr<fcl::CollisionGeometryd>> link_geometry;
  fcl::Halfspaced halfspace;
  std::vector<Obstacle> obstacles;
};

ArmCollisionChecker::ArmCollisionChecker(const RobotModel& robot, std::optional<double> table_z,
                                         const std::vector<ObjectSpec>& objects,
                                         ArmCheckOptions options)
    : impl_(std::make_unique<Impl>(robot, table_z, objects, options)) {}
ArmCollisionChecker::~ArmCollisionChecker() = default;
ArmCollisionChecker::ArmCollisionChecker(ArmCollisionChecker&&) noexcept = default;
ArmCollisionChecker& ArmCollisionChecker::operator=(ArmCollisionChecker&&) noexcept = default;

const ArmCollisionModel& ArmCollisionChecker::model() const {
  return impl_->model;
}

void ArmCollisionChecker::setObjectPose(int object, const Pose& X_WG) {
  impl_->setPose(static_cast<size_t>(object), X_WG);
}

ArmCheckResult ArmCollisionChecker::check(const LinkFrames& frames, const ArmQuery& query) const {
  ArmCheckResult result;
  check(frames, query, result);
  return result;
}

void ArmCollisionChecker::check(const LinkFrames& frames, const ArmQuery& query,
                                ArmCheckResult& out) const {
  const Impl& m = *impl_;
  out.hits.clear();
  out.clearance = std::numeric_limits<double>::infinity();
  out.clearance_link = -1;
  out.clearance_object = -2;
  ArmCollisionModel::Points p;
  m.model.points(frames, p);
  const double cutoff = std::max(query.distance_cutoff, 0.0);

  auto record = [&](int link, int object, double distance, double depth, double tolerance) {
    if (depth > tolerance) {
      auto same = std::find_if(out.hits.begin(), out.hits.end(), [&](const ArmHit& h) {
        return h.link == link && h.object == object;
      });
      if (same == out.hits.end()) {
        out.hits.push_back({link, object, depth});
      } else {
        same->penetration = std::max(same->penetration, depth);
      }
    }
    if (distance < out.clearance) {
      out.clearance = distance;
      out.clearance_link = link;
      out.clearance_object = object;
    }
  };

  const auto& pieces = m.model.pieces();
  for (size_t k = 0; k < pieces.size(); ++k) {
    const ArmPiece& piece = pieces[k];
    // A link the URDF gives collision shapes is checked with them (below); the tool stays.
    if (m.link_shapes.covered[static_cast<size_t>(piece.link)] &&
        piece.to != ArmCollisionModel::kPoints - 1) {
      continue;
    }
    const Vector3& a = p[static_cast<size_t>(piece.from)];
    const Vector3& b = p[static_cast<size_t>(piece.to)];
    const Vector3 u = (b - a) / piece.length;
    const double r = piece.radius;
    const bool capsule = piece.shape == ArmPiece::Shape::Capsule;
    fcl::Transform3d X_WS = fcl::Transform3d::Identity();
    bool placed = false;
    auto place = [&] {
      if (placed) return;
      X_WS.linear() = basisWithZ(u);
      X_WS.translation() = (a + b) / 2;
      placed = true;
    };
    const fcl::CollisionGeometryd& shape = *m.shapes[k];

    if (m.table && !piece.base_mount) {
      // The height of the piece's lowest point above the table top: its distance to the
      // half-space, exact (a capsule's lowest point is r below its lower end, a cylinder's
      // r sqrt(1 - u_z^2), its end disc tilted). fcl::distance takes no half-space (FCL 0.7's
      // GJK has no support function for it); in contact, fcl::collide with the half-space
      // gives the depth.
      const double rim = capsule ? r : r * std::sqrt(std::max(0.0, 1 - u.z() * u.z()));
      const double height = std::min(a.z(), b.z()) - rim - *m.table;
      if (height > 0) {
        if (height <= cutoff) record(piece.link, -1, height, 0, 0);
      } else {
        place();
        record(piece.link, -1, 0, tableDepth(shape, X_WS, m.halfspace), m.options.table_tolerance);
      }
    }
    for (size_t j = 0; j < m.obstacles.size(); ++j) {
      const int object = static_cast<int>(j);
      if (piece.flange_end && (object == query.held || object == query.gripped)) continue;
      const Impl::Obstacle& o = m.obstacles[j];
      // The piece's bounding box in the object's frame against the object: a lower bound.
      const Rotation& R = o.X_WC.linear();
      const Vector3 a_C = R.transpose() * (a - o.X_WC.translation());
      const Vector3 b_C = R.transpose() * (b - o.X_WC.translation());
      const Vector3 lo = a_C.cwiseMin(b_C) - Vector3::Constant(r);
      const Vector3 hi = a_C.cwiseMax(b_C) + Vector3::Constant(r);
      const Vector3 gap = (lo - o.half).cwiseMax(-o.half - hi).cwiseMax(0.0);
      if (gap.squaredNorm() > cutoff * cutoff) continue;
      place();
      fcl::Transform3d X_WO = fcl::Transform3d::Identity();
      X_WO.linear() = R;
      X_WO.translation() = o.X_WC.translation();
      const auto [distance, depth] = boxDistance(shape, X_WS, o.box, X_WO);
      record(piece.link, object, distance, depth, depth > 0 ? m.options.object_tolerance : 0);
    }
  }

  // The URDF's collision shapes: the base link's do not count against the table (its mount),
  // the flange link's not against the gripped or held object (as the flange end's pieces).
  for (size_t k = 0; k < m.link_shapes.shapes.size(); ++k) {
    const LinkCollisionShape& s = m.link_shapes.shapes[k];
    const Pose X = shapeInWorld(frames, s);
    fcl::Transform3d X_WS = fcl::Transform3d::Identity();
    X_WS.linear() = X.linear();
    X_WS.translation() = X.translation();
    const fcl::CollisionGeometryd& shape = *m.link_geometry[k];
    if (m.table && s.link != 0) {
      const double height = lowestZ(s, X) - *m.table;
      if (height > 0) {
        if (height <= cutoff) record(s.link, -1, height, 0, 0);
      } else {
        record(s.link, -1, 0, tableDepth(shape, X_WS, m.halfspace), m.options.table_tolerance);
      }
    }
    const double bound = boundingRadius(s);
    for (size_t j = 0; j < m.obstacles.size(); ++j) {
      const int object = static_cast<int>(j);
      if (s.link == kDof && (object == query.held || object == query.gripped)) continue;
      const Impl::Obstacle& o = m.obstacles[j];
      // The ball around the shape against the box, in the box's frame: a lower bound.
      const Vector3 c_C = o.X_WC.linear().transpose() * (X.translation() - o.X_WC.translation());
      const Vector3 gap = (c_C.cwiseAbs() - o.half).cwiseMax(0.0);
      if (gap.norm() - bound > cutoff) continue;
      fcl::Transform3d X_WO = fcl::Transform3d::Identity();
      X_WO.linear() = o.X_WC.linear();
      X_WO.translation() = o.X_WC.translation();
      const auto [distance, depth] = boxDistance(shape, X_WS, o.box, X_WO);
      record(s.link, object, distance, depth, depth > 0 ? m.options.object_tolerance : 0);
    }
  }
}

}  // namespace pickplace
