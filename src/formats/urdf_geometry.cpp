// The links' visual and collision geometry of a URDF on the frames of the chain, and the mesh
// files found on this machine: package://PKG/PATH and relative paths against the URDF's folder
// (and its parents, for the package), then every --mesh-path folder.
#include <fmt/format.h>

#include <filesystem>
#include <map>
#include <optional>
#include <set>

#include "formats/urdf_reader.hpp"

namespace pickplace::urdf_reader {
namespace {

namespace fs = std::filesystem;

bool isFile(const fs::path& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

std::string canonicalPath(const fs::path& path) {
  std::error_code ec;
  const fs::path resolved = fs::weakly_canonical(path, ec);
  return ec ? path.string() : resolved.string();
}

/// The file a mesh URI names on this machine, or empty.
std::string resolveMesh(const std::string& uri, const fs::path& urdf_folder,
                        const std::vector<std::string>& mesh_paths) {
  std::vector<fs::path> candidates;
  constexpr std::string_view kPackage = "package://", kFile = "file://";
  if (uri.starts_with(kPackage)) {
    const std::string rest = uri.substr(kPackage.size());
    const auto slash = rest.find('/');
    const std::string package = rest.substr(0, slash);
    const std::string inside = slash == std::string::npos ? "" : rest.substr(slash + 1);
    // The URDF usually lives inside its package (PKG/urdf/arm.urdf): look up its folders.
    for (fs::path folder = urdf_folder; !folder.empty(); folder = folder.parent_path()) {
      if (folder.filename() == package) candidates.push_back(folder / inside);
      candidates.push_back(folder / package / inside);
      if (folder == folder.parent_path()) break;
    }
    for (const std::string& dir : mesh_paths) {
      candidates.push_back(fs::path(dir) / package / inside);
      candidates.push_back(fs::path(dir) / inside);
    }
  } else if (uri.starts_with(kFile)) {
    candidates.emplace_back(uri.substr(kFile.size()));
  } else if (fs::path(uri).is_absolute()) {
    candidates.emplace_back(uri);
  } else {
    candidates.push_back(urdf_folder / uri);
    for (const std::string& dir : mesh_paths) candidates.push_back(fs::path(dir) / uri);
  }
  for (const fs::path& candidate : candidates) {
    if (isFile(candidate)) return canonicalPath(candidate);
  }
  return {};
}

struct ShapeReader {
  fs::path urdf_folder;
  const std::vector<std::string>& mesh_paths;
  std::vector<std::string> missing;  // mesh URIs not found

  std::optional<LinkShape> read(const urdf::GeometrySharedPtr& geometry, const urdf::Pose& origin) {
    if (!geometry) return std::nullopt;
    LinkShape shape;
    shape.origin = toPose(origin);
    switch (geometry->type) {
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(*geometry);
        shape.kind = LinkShape::Kind::Box;
        shape.size << box.dim.x, box.dim.y, box.dim.z;
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cylinder = static_cast<const urdf::Cylinder&>(*geometry);
        shape.kind = LinkShape::Kind::Cylinder;
        shape.radius = cylinder.radius;
        shape.length = cylinder.length;
        break;
      }
      case urdf::Geometry::SPHERE:
        shape.kind = LinkShape::Kind::Sphere;
        shape.radius = static_cast<const urdf::Sphere&>(*geometry).radius;
        break;
      case urdf::Geometry::MESH: {
        const auto& mesh = static_cast<const urdf::Mesh&>(*geometry);
        shape.kind = LinkShape::Kind::Mesh;
        shape.mesh_uri = mesh.filename;
        shape.scale << mesh.scale.x, mesh.scale.y, mesh.scale.z;
        shape.mesh_path = resolveMesh(mesh.filename, urdf_folder, mesh_paths);
        if (shape.mesh_path.empty()) missing.push_back(mesh.filename);
        break;
      }
    }
    return shape;
  }
};

struct GeometryWalk {
  const urdf::ModelInterface& model;
  std::map<std::string, int> chain_joint_frame;  // moving joint name -> its frame 1..6
  Pose X_F6;                                     // joint frame 6 in the flange
  ShapeReader& shapes;
  std::vector<LinkGeometry>& out;

  void visit(const urdf::Link& link, int frame, const Pose& X_frame_link) {
    LinkGeometry geometry;
    geometry.name = link.name;
    geometry.frame = frame;
    geometry.X_frame_link = X_frame_link;
    for (const auto& visual : link.visual_array) {
      if (!visual) continue;
      auto shape = shapes.read(visual->geometry, visual->origin);
      if (!shape) continue;
      if (visual->material) {
        const urdf::Color& c = visual->material->color;
        shape->rgba = {c.r, c.g, c.b, c.a};
      }
      geometry.visual.push_back(std::move(*shape));
    }
    for (const auto& collision : link.collision_array) {
      if (!collision) continue;
      if (auto shape = shapes.read(collision->geometry, collision->origin)) {
        geometry.collision.push_back(std::move(*shape));
      }
    }
    out.push_back(std::move(geometry));
    for (const auto& joint : link.child_joints) {
      const auto child = model.getLink(joint->child_link_name);
      if (!child) continue;
      if (joint->type == urdf::Joint::FIXED) {
        visit(*child, frame, X_frame_link * toPose(joint->parent_to_joint_origin_transform));
        continue;
      }
      const auto it = chain_joint_frame.find(joint->name);
      if (it == chain_joint_frame.end()) continue;  // another branch: not part of this robot
      visit(*child, it->second, it->second == kDof ? X_F6 : Pose::Identity());
    }
  }
};

}  // namespace

void readLinkGeometry(const urdf::ModelInterface& model, const UrdfChain& chain,
                      const std::string& source, const UrdfOptions& options, RobotSpec& spec,
                      std::vector<std::string>& warnings) {
  ShapeReader shapes{fs::path(source).parent_path(), options.mesh_paths, {}};
  if (shapes.urdf_folder.empty()) shapes.urdf_folder = ".";
  GeometryWalk walk{model, {}, spec.X_6F.inverse(), shapes, spec.links};
  int frame = 0;
  for (const auto& joint : chain.joints) {
    if (joint->type != urdf::Joint::FIXED) walk.chain_joint_frame[joint->name] = ++frame;
  }
  walk.visit(*model.getRoot(), 0, Pose::Identity());
  if (!shapes.missing.empty()) {
    const std::set<std::string> unique(shapes.missing.begin(), shapes.missing.end());
    warnings.push_back(fmt::format(
        "{}: {} mesh file{} not found on this machine (first: {}; --mesh-path DIR adds a folder "
        "to look in): kinematics are unaffected, the studio draws capsules where a link has "
        "nothing else",
        source, unique.size(), unique.size() == 1 ? "" : "s", *unique.begin()));
  }
}

}  // namespace pickplace::urdf_reader
