#pragma once
// The arm in a cell as MoveIt's FCL checker asks it, the peer of our checker in the benches
// (collision_bench.cpp, route_bench.cpp): one fcl::CollisionObject per link piece (capsules,
// the cylinders ours has), the held object and every body of the cell (the table as a
// half-space, the obstacles, the resting objects), the cell in a
// DynamicAABBTreeCollisionManager, each arm object collided with it, and the self pairs (those
// ours checks) collided directly. Link poses from our FK. Any contact is a collision (MoveIt's
// default, no padding); ours counts a contact deeper than its tolerance. The tool's solids and
// mesh obstacles are not modelled (the benches' cells have none: the constructor refuses them).
#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

#include "pickplace/collision/arm_collision.hpp"
#include "pickplace/collision/cell.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"

namespace pickplace::bench {

inline fcl::Transform3d toFcl(const Pose& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = X.linear();
  T.translation() = X.translation();
  return T;
}

class FclScene {
 public:
  /// `held`: the object the tool holds (-1: none), gripped at X_TO in the TCP frame (its grasp
  /// frame, the centre of its top face, z into it).
  FclScene(const RobotModel& robot, const Cell& cell, const ToolGeometry& tool, int held,
           const Pose& X_TO)
      : robot_(robot), model_(robot), held_(held), X_TO_(X_TO) {
    if (!tool.shapes.empty()) throw std::invalid_argument("FclScene: no tool solids");
    for (const ArmPiece& piece : model_.pieces()) {
      std::shared_ptr<fcl::CollisionGeometryd> g;
      if (piece.shape == ArmPiece::Shape::Capsule) {
        g = std::make_shared<fcl::Capsuled>(piece.radius, piece.length);
      } else {
        g = std::make_shared<fcl::Cylinderd>(piece.radius, piece.length);
      }
      links_.push_back(std::make_unique<fcl::CollisionObjectd>(g));
    }
    if (cell.table_z) {
      cell_.push_back(std::make_unique<fcl::CollisionObjectd>(
          std::make_shared<fcl::Halfspaced>(fcl::Vector3d(0, 0, 1), *cell.table_z)));
    }
    for (const Obstacle& o : cell.obstacles) {
      std::shared_ptr<fcl::CollisionGeometryd> g;
      switch (o.shape) {
        case Obstacle::Shape::Box:
          g = std::make_shared<fcl::Boxd>(o.size);
          break;
        case Obstacle::Shape::Cylinder:
          g = std::make_shared<fcl::Cylinderd>(o.radius, o.height);
          break;
        case Obstacle::Shape::Sphere:
          g = std::make_shared<fcl::Sphered>(o.radius);
          break;
        case Obstacle::Shape::Mesh:
          throw std::invalid_argument("FclScene: no mesh obstacles");
      }
      auto object = std::make_unique<fcl::CollisionObjectd>(g);
      object->setTransform(toFcl(obstacleCentre(o)));
      cell_.push_back(std::move(object));
    }
    for (size_t k = 0; k < cell.objects.size(); ++k) {
      const ObjectSpec& spec = cell.objects[k];
      auto box = std::make_shared<fcl::Boxd>(spec.size);
      if (static_cast<int>(k) == held_) {
        held_size_z_ = spec.size.z();
        held_object_ = std::make_unique<fcl::CollisionObjectd>(box);
        continue;
      }
      auto object = std::make_unique<fcl::CollisionObjectd>(box);
      Pose X_WC = spec.X_WG;
      X_WC.translation() = spec.X_WG * Vector3(0, 0, spec.size.z() / 2);
      object->setTransform(toFcl(X_WC));
      cell_.push_back(std::move(object));
    }
    for (auto& object : cell_) {
      object->computeAABB();
      manager_.registerObject(object.get());
    }
    manager_.setup();
    const ArmCollisionChecker arm(robot, cell, tool);
    const auto& pieces = model_.pieces();
    for (size_t a = 0; a < pieces.size(); ++a) {
      for (size_t b = a + 1; b < pieces.size(); ++b) {
        if (arm.selfPairChecked(pieces[a].link, pieces[b].link)) self_pairs_.emplace_back(a, b);
      }
      // The held object against the links, as ours (docs/collision.md): as link 6, not against
      // the flange end that holds it.
      if (!pieces[a].flange_end && arm.selfPairChecked(kDof, pieces[a].link)) {
        held_pairs_.push_back(a);
      }
    }
  }

  /// Whether anything touches at q.
  bool collides(const JointVector& q) {
    computeLinkFrames(robot_, q, frames_);
    model_.points(frames_, points_);
    const auto& pieces = model_.pieces();
    for (size_t k = 0; k < pieces.size(); ++k) {
      const Vector3 a = points_[static_cast<size_t>(pieces[k].from)];
      const Vector3 b = points_[static_cast<size_t>(pieces[k].to)];
      const Vector3 z = (b - a) / pieces[k].length;
      const Vector3 x =
          (std::abs(z.x()) < 0.9 ? Vector3::UnitX() : Vector3::UnitY()).cross(z).normalized();
      fcl::Transform3d T = fcl::Transform3d::Identity();
      T.linear().col(0) = x;
      T.linear().col(1) = z.cross(x);
      T.linear().col(2) = z;
      T.translation() = (a + b) / 2;
      links_[k]->setTransform(T);
      links_[k]->computeAABB();
    }
    if (held_object_) {
      Pose X_WC = frames_.tcp() * X_TO_;
      X_WC.translation() = X_WC * Vector3(0, 0, held_size_z_ / 2);
      held_object_->setTransform(toFcl(X_WC));
      held_object_->computeAABB();
    }
    struct Data {
      bool hit = false;
    } data;
    auto callback = [](fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* raw) {
      auto* d = static_cast<Data*>(raw);
      fcl::CollisionRequestd request;
      fcl::CollisionResultd result;
      fcl::collide(o1, o2, request, result);
      d->hit = d->hit || result.isCollision();
      return d->hit;
    };
    for (size_t k = 0; k < links_.size() && !data.hit; ++k) {
      if (pieces[k].base_mount) continue;
      manager_.collide(links_[k].get(), &data, callback);
    }
    if (held_object_) {
      if (!data.hit) manager_.collide(held_object_.get(), &data, callback);
      for (const size_t a : held_pairs_) {
        if (data.hit) break;
        data.hit = pairCollides(*held_object_, *links_[a]);
      }
    }
    for (const auto& [a, b] : self_pairs_) {
      if (data.hit) break;
      data.hit = pairCollides(*links_[a], *links_[b]);
    }
    return data.hit;
  }

 private:
  static bool pairCollides(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    fcl::collide(&a, &b, request, result);
    return result.isCollision();
  }

  const RobotModel& robot_;
  ArmCollisionModel model_;
  int held_ = -1;
  Pose X_TO_;
  double held_size_z_ = 0;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> links_, cell_;
  std::unique_ptr<fcl::CollisionObjectd> held_object_;
  fcl::DynamicAABBTreeCollisionManagerd manager_;
  std::vector<std::pair<size_t, size_t>> self_pairs_;
  std::vector<size_t> held_pairs_;
  LinkFrames frames_;
  ArmCollisionModel::Points points_;
};

}  // namespace pickplace::bench
