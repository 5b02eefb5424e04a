#include "pickplace/collision/arm_collision.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <utility>

#include "convex_pair.hpp"
#include "pickplace/collision/link_collision_shapes.hpp"
#include "sphere_sweep.hpp"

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

/// A URDF collision shape as FCL geometry.
std::shared_ptr<fcl::CollisionGeometryd> fclShape(const LinkCollisionShape& s) {
  switch (s.kind) {
    case LinkCollisionShape::Kind::Box:
      return std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
    case LinkCollisionShape::Kind::Cylinder:
      return std::make_shared<fcl::Cylinderd>(s.radius, s.length);
    case LinkCollisionShape::Kind::Sphere:
      break;
  }
  return std::make_shared<fcl::Sphered>(s.radius);
}

/// The lowest point's height of a URDF shape placed at X_WS, m (exact for all three kinds).
double lowestZ(const LinkCollisionShape& s, const Pose& X_WS) {
  const Vector3 zc = X_WS.linear().row(2).transpose();  // world z in the shape's axes
  switch (s.kind) {
    case LinkCollisionShape::Kind::Box:
      return X_WS.translation().z() - 0.5 * s.size.dot(zc.cwiseAbs());
    case LinkCollisionShape::Kind::Cylinder:
      return X_WS.translation().z() - 0.5 * s.length * std::abs(zc.z()) -
             s.radius * convex::sineToAxis(zc, 2);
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

namespace {

fcl::Transform3d toFcl(const Pose& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = X.linear();
  T.translation() = X.translation();
  return T;
}

/// A solid with its frame C (the centre of its bounding box) and the half extents of that box:
/// the cheap bound every pair is culled by.
struct Solid {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  Pose X_WC = Pose::Identity();
  Vector3 half = Vector3::Zero();
  Vector3 centre_offset = Vector3::Zero();  ///< C in the solid's own frame (meshes)
  bool primitive = true;                    ///< FCL's signed distance works on it
  bool cylinder = false;                    ///< a cylinder along C's z, radius half.x()
  bool sphere = false;                      ///< a sphere, radius half.x()
  double bound = 0;                         ///< m: |half|, its bounding sphere's radius
};

/// A box, cylinder (along z, radius half.x) or sphere (radius half.x) centred at X_WC, as the
/// closed forms take it (X_WC must outlive it).
convex::Primitive solidPrimitive(const Pose& X_WC, const Vector3& half, bool cylinder,
                                 bool sphere) {
  convex::Primitive p;
  p.X_WC = &X_WC;
  p.half = half;
  p.radius = half.x();
  p.a = p.b = X_WC.translation();
  if (sphere) {
    p.kind = convex::Primitive::Kind::Sphere;
  } else if (cylinder) {
    p.kind = convex::Primitive::Kind::Cylinder;
    const Vector3 axis = half.z() * X_WC.linear().col(2);
    p.a -= axis;
    p.b += axis;
  } else {
    p.kind = convex::Primitive::Kind::Box;
  }
  return p;
}

/// The gap between a bounding capsule (segment a-b, radius r, in the world) and a solid's
/// bounding box: a lower bound on their distance.
double boundGap(const Vector3& a, const Vector3& b, double r, const Solid& solid) {
  const Rotation& R = solid.X_WC.linear();
  const Vector3 a_C = R.transpose() * (a - solid.X_WC.translation());
  const Vector3 b_C = R.transpose() * (b - solid.X_WC.translation());
  const Vector3 lo = a_C.cwiseMin(b_C) - Vector3::Constant(r);
  const Vector3 hi = a_C.cwiseMax(b_C) + Vector3::Constant(r);
  return (lo - solid.half).cwiseMax(-solid.half - hi).cwiseMax(0.0).norm();
}

/// A new checker's layout id: 1, 2, ... (an address could be reused by the next checker).
std::uint64_t nextLayoutId() {
  static std::atomic<std::uint64_t> last{0};
  return ++last;
}

}  // namespace

struct ArmCollisionChecker::Impl {
  /// One thing on the arm side at a configuration: a link piece (a segment with its radius),
  /// a tool solid or the held object (a point with the radius of its bounding sphere).
  struct Part {
    // No default values: 32 of these are laid out per check, and every field read is written
    // first (a piece's pose fields, a solid's box fields).
    ArmPart id;
    int link;
    int piece;  ///< index into the model's pieces, -1 for a solid
    bool flange_end;
    bool base_mount;
    Vector3 a, b;  ///< the bounding capsule's segment, world
    double bound;  ///< its radius
    const fcl::CollisionGeometryd* geometry;
    Pose X_WC;     ///< solids
    Vector3 half;  ///< solids: the box the bound sphere encloses
    bool primitive;
    bool cylinder;            ///< a solid that is a cylinder (radius half.x, along its z)
    int urdf_shape;           ///< index into link_shapes.shapes for a URDF collision shape, else -1
    convex::Primitive shape;  ///< the closed forms' view of it (X_WC: this part's)

    /// Its pose for FCL: a piece along its segment, a solid at its centre.
    fcl::Transform3d fclPose() const {
      if (piece < 0) return toFcl(X_WC);
      fcl::Transform3d T = fcl::Transform3d::Identity();
      T.linear() = basisWithZ((b - a).normalized());
      T.translation() = (a + b) / 2;
      return T;
    }
  };
  static constexpr size_t kMaxParts = 32;

  Impl(const RobotModel& robot, const Cell& cell, const ToolGeometry& tool_geometry,
       ArmCheckOptions check_options)
      : model(robot), options(check_options), table(cell.table_z), tool(tool_geometry) {
    for (const ArmPiece& piece : model.pieces()) {
      if (piece.shape == ArmPiece::Shape::Capsule) {
        shapes.push_back(std::make_shared<fcl::Capsuled>(piece.radius, piece.length));
      } else {
        shapes.push_back(std::make_shared<fcl::Cylinderd>(piece.radius, piece.length));
      }
    }
    link_shapes = linkCollisionShapes(robot);
    for (const LinkCollisionShape& shape : link_shapes.shapes) {
      link_geometry.push_back(fclShape(shape));
    }
    for (const ToolShape& s : tool.shapes) {
      Solid solid;
      if (s.shape == ToolShape::Shape::Box) {
        solid.geometry = std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
        solid.half = s.size / 2;
      } else {
        solid.geometry = std::make_shared<fcl::Cylinderd>(s.radius, s.height);
        solid.half = Vector3(s.radius, s.radius, s.height / 2);
        solid.cylinder = true;
      }
      tool_solids.push_back(solid);
    }
    for (const ObjectSpec& o : cell.objects) {
      Solid solid;
      solid.geometry = std::make_shared<fcl::Boxd>(o.size.x(), o.size.y(), o.size.z());
      solid.half = o.size / 2;
      objects.push_back(solid);
      object_names.push_back(o.name);
      object_size_z.push_back(o.size.z());
      setPose(objects.size() - 1, o.X_WG);
    }
    std::vector<Vector3> centres;
    std::vector<double> radii;
    for (const Solid& o : objects) {
      centres.push_back(o.X_WC.translation());
      radii.push_back(o.half.norm());
    }
    object_sweep.assign(centres, radii);
    for (const Obstacle& o : cell.obstacles) obstacles.push_back(obstacleSolid(o));
    for (const Obstacle& o : cell.obstacles) obstacle_names.push_back(o.name);
    for (auto* solids : {&tool_solids, &objects, &obstacles}) {
      for (Solid& solid : *solids) solid.bound = solid.half.norm();
    }
    // FCL's default GJK tolerance (1e-6) stops up to 3 % short on a cylinder near a box
    // (tests/unit/convex_pair_test.cpp): 1e-9 for the distance. Not for EPA: at 1e-9 FCL 0.7's
    // EPA fails an assertion (gjk_libccd-inl.h, ComputeVisiblePatch).
    distance_request.distance_tolerance = 1e-9;
    depth_request.enable_signed_distance = true;
    depth_request.enable_nearest_points = true;
    // The self pairs.
    std::array<double, kDof + 1> link_length{};
    for (const ArmPiece& piece : model.pieces()) {
      link_length[static_cast<size_t>(piece.link)] += piece.length;
    }
    for (int a = 0; a <= kDof; ++a) {
      for (int b = a + 2; b <= kDof; ++b) {
        double between = 0;
        for (int k = a + 1; k < b; ++k) between += link_length[static_cast<size_t>(k)];
        // Links that meet through links without length touch at that joint in every pose.
        bool checked = between > model.linkRadius(a) + model.linkRadius(b);
        for (const auto& pair : robot.spec().collision_ignore) {
          if ((pair[0] == a && pair[1] == b) || (pair[0] == b && pair[1] == a)) checked = false;
        }
        self_checked[static_cast<size_t>(a)][static_cast<size_t>(b)] = checked;
        self_checked[static_cast<size_t>(b)][static_cast<size_t>(a)] = checked;
      }
    }
    // The farthest a point of links k.. lies from joint k's axis (beyond it on the chain).
    double tool_reach = 0;
    for (const ToolShape& s : tool.shapes) {
      const double extent =
          s.shape == ToolShape::Shape::Box ? s.size.norm() / 2 : std::hypot(s.radius, s.height / 2);
      tool_reach = std::max({tool_reach, s.X_FS.translation().norm() + extent,
                             (s.X_FS.translation() + s.open_offset).norm() + extent});
    }
    double max_radius = 0;
    for (int k = 0; k <= kDof; ++k) max_radius = std::max(max_radius, model.linkRadius(k));
    tcp_distance = robot.toolFrame().translation().norm();
    for (int joint = 1; joint <= kDof; ++joint) {
      double chain = 0, flange_chain = 0;
      for (const ArmPiece& piece : model.pieces()) {
        if (piece.link < joint) continue;
        chain += piece.length;
        if (piece.to <= 2 * kDof) flange_chain += piece.length;
      }
      reach[static_cast<size_t>(joint - 1)] =
          std::max(chain + max_radius, flange_chain + tool_reach);
      flange_reach[static_cast<size_t>(joint - 1)] = flange_chain;
    }
    layOutSlots();
  }

  /// The parts every check lays out, in its order: the link pieces no URDF shape replaces, the
  /// URDF's shapes, the tool's solids (as far as kMaxParts), then the held object. Their
  /// bounding spheres' radii about their segments' midpoints and, for each, the parts before it
  /// it is checked against (the held object's are the tool's): found once, not per check.
  void layOutSlots() {
    struct Slot {
      int link;
      bool solid;  ///< a tool solid (or the held object): all pieces and shapes, not the flange end
      bool flange_end;
    };
    std::vector<Slot> slots;
    const auto& pieces = model.pieces();
    for (size_t k = 0; k < pieces.size() && slots.size() < kMaxParts; ++k) {
      const ArmPiece& piece = pieces[k];
      // A link the URDF gives collision shapes is checked with them; the tool piece stays.
      if (link_shapes.covered[static_cast<size_t>(piece.link)] &&
          piece.to != ArmCollisionModel::kPoints - 1) {
        continue;
      }
      slot_pieces.push_back(static_cast<int>(k));
      slot_reach.push_back(0.5 * piece.length + piece.radius);
      slots.push_back({piece.link, false, piece.flange_end});
      Part& part = part_templates.emplace_back();
      part.id = {ArmPart::Kind::Link, piece.link};
      part.link = piece.link;
      part.piece = static_cast<int>(k);
      part.flange_end = piece.flange_end;
      part.base_mount = piece.base_mount;
      part.bound = piece.radius;
      part.geometry = shapes[k].get();
      part.primitive = true;
      part.cylinder = false;
      part.urdf_shape = -1;
      part.shape.kind = piece.shape == ArmPiece::Shape::Capsule ? convex::Primitive::Kind::Capsule
                                                                : convex::Primitive::Kind::Cylinder;
      part.shape.radius = piece.radius;
      part.shape.X_WC = nullptr;
      part.shape.half = Vector3::Constant(piece.radius);
    }
    // The URDF's collision shapes, as solids of their links: the base link's does not count
    // against the table (its mount), the flange link's not against the gripped or held object.
    for (size_t s = 0; s < link_shapes.shapes.size() && slots.size() < kMaxParts; ++s) {
      const LinkCollisionShape& shape = link_shapes.shapes[s];
      slot_reach.push_back(boundingRadius(shape));
      slots.push_back({shape.link, false, shape.link == kDof});
      Part& part = part_templates.emplace_back();
      part.id = {ArmPart::Kind::Link, shape.link};
      part.link = shape.link;
      part.piece = -1;
      part.urdf_shape = static_cast<int>(s);
      part.flange_end = shape.link == kDof;
      part.base_mount = shape.link == 0;
      part.bound = boundingRadius(shape);
      part.half = shape.kind == LinkCollisionShape::Kind::Box
                      ? Vector3(shape.size / 2)
                      : Vector3(shape.radius, shape.radius,
                                shape.kind == LinkCollisionShape::Kind::Sphere ? shape.radius
                                                                               : shape.length / 2);
      part.cylinder = shape.kind == LinkCollisionShape::Kind::Cylinder;
      part.primitive = true;
      part.geometry = link_geometry[s].get();
    }
    for (size_t s = 0; s < tool_solids.size() && slots.size() < kMaxParts; ++s) {
      const Solid& solid = tool_solids[s];
      slot_reach.push_back(solid.bound);
      slots.push_back({kDof, true, true});
      Part& part = part_templates.emplace_back();
      part.id = {ArmPart::Kind::Tool, static_cast<int>(s)};
      part.link = kDof;
      part.piece = -1;
      part.urdf_shape = -1;
      part.flange_end = true;
      part.base_mount = false;
      part.half = solid.half;
      part.bound = solid.bound;
      part.cylinder = solid.cylinder;
      part.primitive = true;
      part.geometry = solid.geometry.get();
    }
    static_parts = slots.size();
    slots.push_back({kDof, true, true});  // the held object
    self_from.assign(slots.size() + 1, 0);
    for (size_t k = 0; k < slots.size(); ++k) {
      const Slot& part = slots[k];
      for (size_t j = 0; j < static_parts; ++j) {
        const Slot& other = slots[j];
        if (other.solid || (!part.solid && j >= k)) continue;
        if (!self_checked[static_cast<size_t>(part.link)][static_cast<size_t>(other.link)]) {
          continue;
        }
        // The tool sits on the flange end and holds beneath it.
        if (part.solid && other.flange_end) continue;
        self_others.push_back(static_cast<std::uint8_t>(j));
      }
      self_from[k + 1] = self_others.size();
    }
  }

  Solid obstacleSolid(const Obstacle& o) {
    Solid solid;
    switch (o.shape) {
      case Obstacle::Shape::Box:
        solid.geometry = std::make_shared<fcl::Boxd>(o.size.x(), o.size.y(), o.size.z());
        solid.half = o.size / 2;
        break;
      case Obstacle::Shape::Cylinder:
        solid.geometry = std::make_shared<fcl::Cylinderd>(o.radius, o.height);
        solid.half = Vector3(o.radius, o.radius, o.height / 2);
        solid.cylinder = true;
        break;
      case Obstacle::Shape::Sphere:
        solid.geometry = std::make_shared<fcl::Sphered>(o.radius);
        solid.half = Vector3::Constant(o.radius);
        solid.sphere = true;
        break;
      case Obstacle::Shape::Mesh: {
        auto mesh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
        std::vector<fcl::Vector3d> points(o.mesh.vertices.begin(), o.mesh.vertices.end());
        std::vector<fcl::Triangle> triangles;
        Vector3 lo = Vector3::Constant(std::numeric_limits<double>::infinity());
        Vector3 hi = -lo;
        for (const Vector3& v : o.mesh.vertices) {
          lo = lo.cwiseMin(v);
          hi = hi.cwiseMax(v);
        }
        for (const auto& t : o.mesh.triangles) {
          triangles.emplace_back(static_cast<size_t>(t[0]), static_cast<size_t>(t[1]),
                                 static_cast<size_t>(t[2]));
        }
        mesh->beginModel();
        mesh->addSubModel(points, triangles);
        mesh->endModel();
        solid.geometry = mesh;
        solid.centre_offset = o.mesh.vertices.empty() ? Vector3::Zero() : Vector3((lo + hi) / 2);
        solid.half = o.mesh.vertices.empty() ? Vector3::Zero() : Vector3((hi - lo) / 2);
        solid.primitive = false;
        break;
      }
    }
    const Pose X_centre = obstacleCentre(o);
    solid.X_WC = X_centre;
    solid.X_WC.translation() = X_centre * solid.centre_offset;
    return solid;
  }

  void setPose(size_t i, const Pose& X_WG) {
    Solid& o = objects[i];
    o.X_WC = X_WG;
    o.X_WC.translation() = X_WG * Vector3(0, 0, object_size_z[i] / 2);
    if (i < object_sweep.size()) object_sweep.move(static_cast<int>(i), o.X_WC.translation());
  }

  /// The solid's own frame for FCL (its geometry is centred on it except for a mesh).
  static fcl::Transform3d fclPose(const Solid& solid) {
    fcl::Transform3d T = toFcl(solid.X_WC);
    T.translation() = solid.X_WC * (-solid.centre_offset);
    return T;
  }

  double tolerance(const CellBody& body) const {
    return body.kind == CellBody::Kind::Table ? options.table_tolerance : options.object_tolerance;
  }

  ArmCollisionModel model;
  ArmCheckOptions options;
  std::optional<double> table;
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> shapes;
  /// A URDF's collision shapes: they replace the capsules of the links they cover.
  LinkCollisionShapes link_shapes;
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> link_geometry;
  ToolGeometry tool;
  std::vector<Solid> tool_solids;
  std::vector<Solid> objects;
  SphereSweep object_sweep;  ///< the objects' bounding spheres along x: the broad phase
  std::vector<std::string> object_names;
  std::vector<double> object_size_z;
  std::vector<Solid> obstacles;
  std::vector<std::string> obstacle_names;
  std::array<std::array<bool, kDof + 1>, kDof + 1> self_checked{};
  std::array<double, kDof> reach{};         ///< m, beyond joint k (links, tool solids)
  std::array<double, kDof> flange_reach{};  ///< m, joint k's axis to the flange along the chain
  double tcp_distance = 0;                  ///< |X_FT.translation|
  fcl::DistanceRequestd distance_request;   ///< unsigned: negative when they intersect
  fcl::DistanceRequestd depth_request;      ///< signed: GJK + EPA, the least translation
  fcl::CollisionRequestd contact_request{16, true};
  /// Which checker laid out a thread's parts last (check): unique over the process, never 0.
  const std::uint64_t layout_id = nextLayoutId();
  size_t static_parts = 0;  ///< the parts before the held object (layOutSlots)
  /// Those parts' fields that no configuration changes (kind, index, radius, FCL shape, box).
  std::vector<Part> part_templates;
  std::vector<int> slot_pieces;    ///< the pieces among them, in order
  std::vector<double> slot_reach;  ///< m, theirs
  /// Part k is checked against parts self_others[self_from[k] .. self_from[k + 1]).
  std::vector<std::uint8_t> self_others;
  std::vector<size_t> self_from;
};

ArmCollisionChecker::ArmCollisionChecker(const RobotModel& robot, std::optional<double> table_z,
                                         const std::vector<ObjectSpec>& objects,
                                         ArmCheckOptions options)
    : impl_(std::make_unique<Impl>(robot, Cell{table_z, objects, {}}, ToolGeometry{}, options)) {}
ArmCollisionChecker::ArmCollisionChecker(const RobotModel& robot, const Cell& cell,
                                         const ToolGeometry& tool, ArmCheckOptions options)
    : impl_(std::make_unique<Impl>(robot, cell, tool, options)) {}
ArmCollisionChecker::~ArmCollisionChecker() = default;
ArmCollisionChecker::ArmCollisionChecker(ArmCollisionChecker&&) noexcept = default;
ArmCollisionChecker& ArmCollisionChecker::operator=(ArmCollisionChecker&&) noexcept = default;

const ArmCollisionModel& ArmCollisionChecker::model() const {
  return impl_->model;
}

const ArmCheckOptions& ArmCollisionChecker::options() const {
  return impl_->options;
}

void ArmCollisionChecker::setObjectPose(int object, const Pose& X_WG) {
  impl_->setPose(static_cast<size_t>(object), X_WG);
}

bool ArmCollisionChecker::selfPairChecked(int link_a, int link_b) const {
  return impl_->self_checked[static_cast<size_t>(link_a)][static_cast<size_t>(link_b)];
}

std::string ArmCollisionChecker::partLabel(const ArmPart& part) const {
  switch (part.kind) {
    case ArmPart::Kind::Link:
      return impl_->model.linkLabel(part.index);
    case ArmPart::Kind::Tool:
      return fmt::format("tool '{}'", impl_->tool.shapes[static_cast<size_t>(part.index)].name);
    case ArmPart::Kind::Held:
      return fmt::format("the held object '{}'",
                         impl_->object_names[static_cast<size_t>(part.index)]);
  }
  return "";
}

std::string ArmCollisionChecker::bodyName(const CellBody& body) const {
  switch (body.kind) {
    case CellBody::Kind::Table:
      return "table";
    case CellBody::Kind::Object:
      return impl_->object_names[static_cast<size_t>(body.index)];
    case CellBody::Kind::Obstacle:
      return impl_->obstacle_names[static_cast<size_t>(body.index)];
    case CellBody::Kind::Link:
      return impl_->model.linkLabel(body.index);
  }
  return "";
}

std::string ArmCollisionChecker::bodyLabel(const CellBody& body) const {
  switch (body.kind) {
    case CellBody::Kind::Table:
      return "the table";
    case CellBody::Kind::Object:
      return fmt::format("object '{}'", bodyName(body));
    case CellBody::Kind::Obstacle:
      return fmt::format("obstacle '{}'", bodyName(body));
    case CellBody::Kind::Link:
      return bodyName(body);
  }
  return "";
}

double ArmCollisionChecker::heldReach(int object, const Pose& X_TO) const {
  if (object < 0) return 0;
  ObjectSpec spec;
  spec.size = impl_->objects[static_cast<size_t>(object)].half * 2;
  double reach = 0;
  for (const Vector3& corner : boxCorners(spec, X_TO)) reach = std::max(reach, corner.norm());
  return reach;
}

double ArmCollisionChecker::displacementBound(const JointVector& q0, const JointVector& q1,
                                              double held_reach) const {
  const Impl& m = *impl_;
  double bound = 0;
  for (int i = 0; i < kDof; ++i) {
    const auto k = static_cast<size_t>(i);
    const double r = std::max(m.reach[k], m.flange_reach[k] + m.tcp_distance + held_reach);
    bound += std::abs(q1[i] - q0[i]) * r;
  }
  return bound;
}

namespace {

/// The lever arms of the parts at these frames (ArmQuery::lever_arms): per joint, the largest
/// distance of a part it moves from its axis, a capsule's from its segment's ends (the distance
/// to a line is convex along the segment), plus the largest radius among them (one root per
/// joint, not one per part: a bound all the same). A piece that starts where the one before it
/// ended (the chain's points) has that end measured once.
template <class Part>
void leverArms(const LinkFrames& frames, const Part* parts, size_t count, JointVector& out) {
  for (int i = 0; i < kDof; ++i) {
    const auto k = static_cast<size_t>(i);
    if (frames.prismatic[k]) {
      out[i] = 1;
      continue;
    }
    const Vector3& o = frames.axis_point[k];
    const Vector3& z = frames.axis_direction[k];
    double far = 0, radius = 0;  // m^2, m
    const Vector3* last = nullptr;
    for (size_t n = 0; n < count; ++n) {
      const Part& part = parts[n];
      if (part.link <= i) continue;  // not moved by joint i
      if (last == nullptr || part.a != *last)
        far = std::max(far, (part.a - o).cross(z).squaredNorm());
      if (part.b != part.a) far = std::max(far, (part.b - o).cross(z).squaredNorm());
      last = &part.b;
      radius = std::max(radius, part.bound);
    }
    out[i] = std::sqrt(far) + radius;
  }
}

}  // namespace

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
  out.clearance_part = {};
  out.clearance_body = {CellBody::Kind::Table, -2};
  out.self_clearance = std::numeric_limits<double>::infinity();
  out.self_part = {};
  out.self_body = {CellBody::Kind::Link, -2};
  out.signed_clearance = std::numeric_limits<double>::infinity();
  out.self_signed_clearance = std::numeric_limits<double>::infinity();
  out.contact_margin = std::numeric_limits<double>::infinity();
  ArmCollisionModel::Points p;
  m.model.points(frames, p);
  const double cutoff = std::max(query.distance_cutoff, 0.0);
  const double self_cutoff = std::max(
      std::isfinite(query.self_distance_cutoff) ? query.self_distance_cutoff : cutoff, 0.0);
  // With bounds (a margin, a yes/no answer) only the least distances count: a pair whose bound
  // lies beyond the least so far cannot change them and is not measured. Hits are never left
  // out (their bound is 0).
  auto cellCutoff = [&] {
    if (!query.distances_as_bounds) return cutoff;
    // A pair beyond all three changes none of them (its tolerance only adds to its margin).
    return std::clamp(std::max({out.clearance, out.signed_clearance, out.contact_margin}), 0.0,
                      cutoff);
  };
  auto selfCutoff = [&] {
    if (!query.distances_as_bounds) return self_cutoff;
    return std::clamp(std::max(out.self_clearance, out.self_signed_clearance), 0.0, self_cutoff);
  };

  const fcl::DistanceRequestd& distance_request = m.distance_request;
  const fcl::DistanceRequestd& depth_request = m.depth_request;
  const fcl::CollisionRequestd& contact_request = m.contact_request;

  auto record = [&](const ArmPart& part, int link, const CellBody& body, double distance,
                    double depth) {
    const bool hit = depth > m.tolerance(body);
    // A yes/no answer keeps the hits alone.
    if (query.first_hit && !hit) return;
    const double signed_distance = depth > 0 ? -depth : distance;
    if (hit) {
      auto same = std::find_if(out.hits.begin(), out.hits.end(),
                               [&](const ArmHit& h) { return h.part == part && h.body == body; });
      if (same == out.hits.end()) {
        const int object = body.kind == CellBody::Kind::Object ? body.index : -1;
        out.hits.push_back({link, object, depth, part, body});
      } else {
        same->penetration = std::max(same->penetration, depth);
      }
    }
    if (body.kind == CellBody::Kind::Link) {
      out.self_signed_clearance = std::min(out.self_signed_clearance, signed_distance);
      if (distance < out.self_clearance) {
        out.self_clearance = distance;
        out.self_part = part;
        out.self_body = body;
      }
      return;
    }
    out.signed_clearance = std::min(out.signed_clearance, signed_distance);
    out.contact_margin = std::min(out.contact_margin, signed_distance + m.tolerance(body));
    // The held object sits on its support when gripped and let go: no approach to report.
    const bool on_support =
        part.kind == ArmPart::Kind::Held && body.kind != CellBody::Kind::Obstacle;
    if (!on_support && distance < out.clearance) {
      out.clearance = distance;
      out.clearance_link = link;
      out.clearance_object = body.kind == CellBody::Kind::Object ? body.index : -1;
      out.clearance_part = part;
      out.clearance_body = body;
    }
  };
  /// FCL's distance of a pair and, in contact, its depth: the signed distance (GJK + EPA) for
  /// two primitives, the deepest contact otherwise.
  auto fclMeasure = [&](const fcl::CollisionGeometryd& a, const fcl::Transform3d& X_a,
                        const fcl::CollisionGeometryd& b, const fcl::Transform3d& X_b,
                        bool primitive, double& distance, double& depth) {
    fcl::DistanceResultd distance_result;
    distance = fcl::distance(&a, X_a, &b, X_b, distance_request, distance_result);
    depth = 0;
    if (distance >= 0) return;
    distance = 0;
    if (primitive) {
      fcl::DistanceResultd signed_result;
      depth = -fcl::distance(&a, X_a, &b, X_b, depth_request, signed_result);
    } else {
      fcl::CollisionResultd contact;
      fcl::collide(&a, X_a, &b, X_b, contact_request, contact);
      for (size_t c = 0; c < contact.numContacts(); ++c) {
        depth = std::max(depth, contact.getContact(c).penetration_depth);
      }
    }
    depth = std::max(depth, 0.0);
  };
  /// A pair in closed form where that answers it (collision/convex_pair.hpp; a bound only when
  /// the query allows one), otherwise with FCL. `other_shape` null: a mesh.
  auto measure = [&](const Impl::Part& part, const convex::Primitive* other_shape,
                     const fcl::CollisionGeometryd& other, auto&& other_pose, bool primitive,
                     double tolerance, double within, double& distance, double& depth) {
    if (other_shape != nullptr) {
      const convex::Answer answer = !query.distances_as_bounds    ? convex::Answer::Exact
                                    : query.first_hit             ? convex::Answer::Contact
                                    : query.margin_only           ? convex::Answer::Margin
                                    : !query.hit_depths_as_bounds ? convex::Answer::Bounds
                                    : query.contact_sign_only     ? convex::Answer::Sign
                                                                  : convex::Answer::HitsBounded;
      const std::optional<convex::PairMeasure> closed =
          convex::measure(part.shape, *other_shape, answer, tolerance, within);
      if (closed) {
        distance = closed->distance;
        depth = closed->depth;
        return;
      }
    }
    fclMeasure(*part.geometry, part.fclPose(), other, other_pose(), primitive && part.primitive,
               distance, depth);
  };

  // The parts at this configuration: the link pieces, the tool's solids, the held object.
  // Per thread, not per call: 32 parts are 11 kB, and laying them out each check cost a fifth
  // of it (measured). Every field a check reads is written first. The fields no configuration
  // changes come from the checker's templates, copied only when another checker laid the parts
  // out last in this thread (a router alternates two at most).
  thread_local std::array<Impl::Part, Impl::kMaxParts> parts;
  thread_local std::uint64_t parts_laid_out_by = 0;  // an Impl's layout_id; 0: none
  if (parts_laid_out_by != m.layout_id) {
    std::copy(m.part_templates.begin(), m.part_templates.end(), parts.begin());
    parts_laid_out_by = m.layout_id;
  }
  size_t count = 0;
  const auto& pieces = m.model.pieces();
  for (const int k : m.slot_pieces) {
    const ArmPiece& piece = pieces[static_cast<size_t>(k)];
    Impl::Part& part = parts[count++];
    part.a = part.shape.a = p[static_cast<size_t>(piece.from)];
    part.b = part.shape.b = p[static_cast<size_t>(piece.to)];
  }
  for (size_t s = 0; s < m.link_shapes.shapes.size() && count < Impl::kMaxParts; ++s) {
    const LinkCollisionShape& shape = m.link_shapes.shapes[s];
    Impl::Part& part = parts[count++];
    part.X_WC = shapeInWorld(frames, shape);
    part.a = part.b = part.X_WC.translation();
    part.shape = solidPrimitive(part.X_WC, part.half, part.cylinder,
                                shape.kind == LinkCollisionShape::Kind::Sphere);
  }
  const Pose& X_WF = frames.flange();
  for (size_t s = 0; s < m.tool_solids.size() && count < Impl::kMaxParts; ++s) {
    Impl::Part& part = parts[count++];
    part.X_WC = X_WF * m.tool.shapes[s].at(query.gripper_closed);
    part.a = part.b = part.X_WC.translation();
    part.shape = solidPrimitive(part.X_WC, part.half, part.cylinder, false);
  }
  if (query.held >= 0 && count < Impl::kMaxParts) {
    const auto h = static_cast<size_t>(query.held);
    Pose X_WC = query.X_WG_held ? *query.X_WG_held : m.objects[h].X_WC;
    if (query.X_WG_held)
      X_WC.translation() = *query.X_WG_held * Vector3(0, 0, m.object_size_z[h] / 2);
    Impl::Part& part = parts[count++];
    part.id = {ArmPart::Kind::Held, query.held};
    part.link = kDof;
    part.piece = -1;
    part.urdf_shape = -1;
    part.flange_end = true;  // the tool holds it
    part.base_mount = false;
    part.X_WC = X_WC;
    part.a = part.b = X_WC.translation();
    part.half = m.objects[h].half;
    part.bound = m.objects[h].bound;
    part.primitive = true;
    part.cylinder = false;
    part.geometry = m.objects[h].geometry.get();
    part.shape = solidPrimitive(part.X_WC, part.half, false, false);
  }

  if (query.lever_arms != nullptr) leverArms(frames, parts.data(), count, *query.lever_arms);

  // Each part's bounding sphere about the middle of its segment: the first cull of every pair.
  // A piece's length is constant (its links are rigid); a solid's segment is a point.
  auto reachOf = [&](size_t k) { return k < m.static_parts ? m.slot_reach[k] : parts[k].bound; };
  // The broad phase: with a finite cutoff only the objects whose bounding spheres come within
  // it of the box around every part's bounding sphere can pass the pair test below (it measures
  // none farther than the cutoff from a part's sphere), found along x (collision/sphere_sweep.hpp)
  // in the order the objects are numbered, so the answer is the same as over every object.
  thread_local std::vector<int> near_objects;
  // A few objects are culled pair by pair faster than the box is built (the post cell's one).
  constexpr size_t kSweepFrom = 8;
  const bool sweep = std::isfinite(cutoff) && m.objects.size() >= kSweepFrom;
  if (sweep) {
    Vector3 lo = Vector3::Constant(std::numeric_limits<double>::infinity());
    Vector3 hi = -lo;
    for (size_t k = 0; k < count; ++k) {
      const Vector3 centre = (parts[k].a + parts[k].b) / 2;
      lo = lo.cwiseMin(centre - Vector3::Constant(reachOf(k)));
      hi = hi.cwiseMax(centre + Vector3::Constant(reachOf(k)));
    }
    // 1 nm more than the pair test's reach: rounding never leaves out a pair it would measure.
    m.object_sweep.near(lo, hi, cutoff + 1e-9, near_objects);
  }
  // The table: the height of each part's lowest point above its top, exact for these shapes,
  // and so is its depth below it: the least translation out of a half-space (FCL's contact
  // depth against an fcl::Halfspace, without the call; fcl::distance takes no half-space, FCL
  // 0.7's GJK has no support function for it).
  auto againstTable = [&](const Impl::Part& part) {
    if (!m.table || part.base_mount) return;
    double height = 0;
    if (part.piece >= 0) {
      // A capsule's lowest point is r below its lower end, a cylinder's r sqrt(1 - u_z^2), its
      // end disc tilted (from u_x and u_y: convex::sineToAxis).
      const ArmPiece& piece = pieces[static_cast<size_t>(part.piece)];
      const Vector3 u = (part.b - part.a) / piece.length;
      const double r = piece.radius;
      const double rim = piece.shape == ArmPiece::Shape::Capsule ? r : r * convex::sineToAxis(u, 2);
      height = std::min(part.a.z(), part.b.z()) - rim - *m.table;
    } else if (part.urdf_shape >= 0) {
      height =
          lowestZ(m.link_shapes.shapes[static_cast<size_t>(part.urdf_shape)], part.X_WC) - *m.table;
    } else {
      // A solid's lowest point: a box's lowest corner, a cylinder's lowest rim point.
      const Rotation& R = part.X_WC.linear();
      const double u_z = R(2, 2);
      const double down = part.cylinder ? part.half.z() * std::abs(u_z) +
                                              part.half.x() * convex::sineToAxis(R.col(2), 2)
                                        : part.half.dot(R.row(2).cwiseAbs().transpose());
      height = part.X_WC.translation().z() - down - *m.table;
    }
    const CellBody table_body{CellBody::Kind::Table, -1};
    if (height > 0) {
      if (height <= cutoff) record(part.id, part.link, table_body, height, 0);
    } else {
      record(part.id, part.link, table_body, 0, -height);
    }
  };
  // A yes/no answer asks the table of every part first: it is the cheapest pair and, over the
  // workspace, the most often hit (half of random configurations in the post cell).
  if (query.first_hit) {
    for (size_t k = 0; k < count; ++k) againstTable(parts[k]);
    if (!out.hits.empty()) return;
  }
  // Read once: the stores below may alias the vectors' sizes as far as the compiler knows.
  const int object_count = static_cast<int>(m.objects.size());
  const int obstacle_count = static_cast<int>(m.obstacles.size());
  // A part against a solid of the cell: the part's bounding capsule against the solid's box,
  // then the pair measured.
  auto against = [&](const Impl::Part& part, const Solid& solid, const CellBody& body) {
    const double within = cellCutoff();
    if (boundGap(part.a, part.b, part.bound, solid) > within) return;
    double distance = 0, depth = 0;
    if (solid.primitive) {
      const convex::Primitive shape =
          solidPrimitive(solid.X_WC, solid.half, solid.cylinder, solid.sphere);
      measure(
          part, &shape, *solid.geometry, [&] { return Impl::fclPose(solid); }, true,
          m.tolerance(body), within, distance, depth);
    } else {
      measure(
          part, nullptr, *solid.geometry, [&] { return Impl::fclPose(solid); }, false,
          m.tolerance(body), within, distance, depth);
    }
    record(part.id, part.link, body, distance, depth);
  };
  // A router's clearance (its least distances, hits and their sign; no labels) takes the pairs
  // of the parts and the solids nearest first, by their bounding spheres: the pairs farther
  // than the least found are then bounded, not measured. In the parts' order a long cutoff (a
  // step of the continuous check) had pair after pair measured, each a little closer than the
  // last (24 per check in the 64-box pallet, 5.5 nearest first). The least distances and the
  // hits are the same in any order; only the labels of exact ties could differ, and the
  // order of the hits, which that query does not read.
  struct Candidate {
    double gap;  ///< m: the bounding spheres' gap, a bound on the pair's distance
    size_t part;
    const Solid* solid;
    CellBody body;
  };
  thread_local std::vector<Candidate> nearest_first;
  const bool best_first = query.hit_depths_as_bounds;
  if (best_first) nearest_first.clear();
  for (size_t k = 0; k < count; ++k) {
    const Impl::Part& part = parts[k];
    if (!query.first_hit) againstTable(part);
    // The objects and the obstacles.
    const Vector3 part_centre = (part.a + part.b) / 2;
    const double part_reach = reachOf(k);
    // Bounding spheres first, in the loops (most pairs end there), then the part's bounding
    // capsule against the solid's box.
    auto spheresApart = [&](const Solid& solid) {
      const double gap = part_reach + solid.bound + cellCutoff();
      return (solid.X_WC.translation() - part_centre).squaredNorm() > gap * gap;
    };
    auto againstSolid = [&](const Solid& solid, const CellBody& body) {
      if (spheresApart(solid)) return;
      if (!best_first) return against(part, solid, body);
      const double gap = (solid.X_WC.translation() - part_centre).norm() - part_reach - solid.bound;
      nearest_first.push_back({gap, k, &solid, body});
    };
    auto againstObject = [&](int object) {
      if (object == query.held) return;  // itself, or what the arm holds
      if (part.flange_end && object == query.gripped) return;
      againstSolid(m.objects[static_cast<size_t>(object)], {CellBody::Kind::Object, object});
    };
    if (sweep) {
      for (const int object : near_objects) againstObject(object);
    } else {
      for (int j = 0; j < object_count; ++j) againstObject(j);
    }
    for (int j = 0; j < obstacle_count; ++j) {
      againstSolid(m.obstacles[static_cast<size_t>(j)], {CellBody::Kind::Obstacle, j});
    }
    if (query.first_hit && !out.hits.empty()) return;
    // The arm itself: against the link pieces before this part.
    if (!query.self) continue;
    // The pairs of links that are not adjacent (the held object's are the tool's, layOutSlots).
    const size_t slot = k < m.static_parts ? k : m.static_parts;
    for (size_t pair = m.self_from[slot]; pair < m.self_from[slot + 1]; ++pair) {
      const size_t j = m.self_others[pair];
      const Impl::Part& other = parts[j];
      // Their bounding spheres first (the segments' midpoints, half lengths plus radii): most
      // pairs are farther apart than a check asks.
      const double within = selfCutoff();
      const double gap = within + part_reach + m.slot_reach[j];
      if ((part.a + part.b - other.a - other.b).squaredNorm() > 4 * gap * gap) continue;
      const double bound =
          convex::segmentDistance(part.a, part.b, other.a, other.b) - part.bound - other.bound;
      if (bound > within) continue;
      double distance = std::max(bound, 0.0), depth = std::max(-bound, 0.0);
      // Two capsules: the bound is their signed distance.
      const bool capsules = part.shape.kind == convex::Primitive::Kind::Capsule &&
                            other.shape.kind == convex::Primitive::Kind::Capsule;
      if (!capsules) {
        measure(
            part, &other.shape, *other.geometry, [&] { return other.fclPose(); }, true,
            m.options.object_tolerance, within, distance, depth);
      }
      record(part.id, part.link, {CellBody::Kind::Link, other.link}, distance, depth);
    }
    if (query.first_hit && !out.hits.empty()) return;
  }
  if (!best_first) return;
  // A heap: most candidates lie beyond the least once the nearest few are measured, and are
  // never ordered.
  auto farther = [](const Candidate& a, const Candidate& b) { return a.gap > b.gap; };
  std::make_heap(nearest_first.begin(), nearest_first.end(), farther);
  for (auto end = nearest_first.end(); end != nearest_first.begin(); --end) {
    std::pop_heap(nearest_first.begin(), end, farther);
    const Candidate& c = *(end - 1);
    // 1 nm more than the gap's rounding: the pair test below decides those nearer.
    if (c.gap > cellCutoff() + 1e-9) break;  // so are all the others
    against(parts[c.part], *c.solid, c.body);
  }
}

}  // namespace pickplace
