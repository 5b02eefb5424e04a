// URDF collision elements as the checker's shapes; meshes as the box around their vertices.
#include "pickplace/collision/link_collision_shapes.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <assimp/Importer.hpp>
#include <limits>
#include <optional>

namespace pickplace {
namespace {

/// The bounding box of a mesh file's vertices (all its meshes, node transforms applied), or
/// nullopt when assimp cannot read it or it has no vertices.
struct Bounds {
  Vector3 lo, hi;
};

void addNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, Bounds& b) {
  const aiMatrix4x4 X = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = X * mesh.mVertices[v];
      const Vector3 q(p.x, p.y, p.z);
      b.lo = b.lo.cwiseMin(q);
      b.hi = b.hi.cwiseMax(q);
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) addNode(scene, *node.mChildren[c], X, b);
}

std::optional<Bounds> meshBounds(const std::string& path) {
  Assimp::Importer importer;
  // No post-processing but the one that keeps vertices as the file has them; DAE's up axis and
  // unit are applied by the importer as three.js's ColladaLoader applies them.
  const aiScene* scene = importer.ReadFile(path, 0);
  if (!scene || !scene->mRootNode) return std::nullopt;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Bounds b{Vector3::Constant(kInf), Vector3::Constant(-kInf)};
  addNode(*scene, *scene->mRootNode, aiMatrix4x4(), b);
  if (!(b.lo.array() <= b.hi.array()).all()) return std::nullopt;
  return b;
}

/// The shape as the checker's, or nullopt for a mesh that cannot be read.
std::optional<LinkCollisionShape> convert(const LinkGeometry& link, const LinkShape& shape) {
  LinkCollisionShape out;
  out.link = link.frame;
  out.X_frame_shape = link.X_frame_link * shape.origin;
  switch (shape.kind) {
    case LinkShape::Kind::Box:
      out.kind = LinkCollisionShape::Kind::Box;
      out.size = shape.size;
      return out;
    case LinkShape::Kind::Cylinder:
      out.kind = LinkCollisionShape::Kind::Cylinder;
      out.radius = shape.radius;
      out.length = shape.length;
      return out;
    case LinkShape::Kind::Sphere:
      out.kind = LinkCollisionShape::Kind::Sphere;
      out.radius = shape.radius;
      return out;
    case LinkShape::Kind::Mesh:
      break;
  }
  if (shape.mesh_path.empty()) return std::nullopt;
  const auto bounds = meshBounds(shape.mesh_path);
  if (!bounds) return std::nullopt;
  // Scaled per axis: the box of the scaled vertices is the scaled box (|scale| for mirrors).
  const Vector3 lo = bounds->lo.cwiseProduct(shape.scale),
                hi = bounds->hi.cwiseProduct(shape.scale);
  out.kind = LinkCollisionShape::Kind::Box;
  out.size = (hi - lo).cwiseAbs();
  out.X_frame_shape = out.X_frame_shape * Pose(Eigen::Translation3d((lo + hi) / 2));
  return out;
}

}  // namespace

LinkCollisionShapes linkCollisionShapes(const RobotModel& robot) {
  LinkCollisionShapes out;
  std::array<bool, kDof + 1> failed{};
  for (const LinkGeometry& link : robot.spec().links) {
    if (link.frame < 0 || link.frame > kDof) continue;
    const auto k = static_cast<size_t>(link.frame);
    for (const LinkShape& shape : link.collision) {
      if (auto converted = convert(link, shape)) {
        out.shapes.push_back(*converted);
        out.covered[k] = true;
        continue;
      }
      failed[k] = true;
      out.warnings.push_back(fmt::format(
          "link '{}': collision mesh {} {}: the link keeps its capsules", link.name, shape.mesh_uri,
          shape.mesh_path.empty() ? "is not on this machine" : "cannot be read"));
    }
  }
  for (size_t k = 0; k < out.covered.size(); ++k) out.covered[k] = out.covered[k] && !failed[k];
  std::erase_if(out.shapes, [&](const LinkCollisionShape& s) {
    return !out.covered[static_cast<size_t>(s.link)];
  });
  return out;
}

}  // namespace pickplace
