// The cell's fixed obstacles (`obstacles:`: boxes, cylinders, spheres, STL meshes) and the
// tool's solids on the flange (`tool.geometry`), docs/task-file.md.
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <assimp/Importer.hpp>

#include <filesystem>
#include <set>

#include "formats/task_reader.hpp"
#include "pickplace/formats/task_file.hpp"

namespace pickplace::task_reader {
namespace {

constexpr std::string_view kObstacleKeys[] = {"name", "box", "cylinder", "sphere",
                                              "mesh", "at",  "color"};
constexpr std::string_view kShapeKeys[] = {"box", "cylinder", "sphere", "mesh"};
constexpr std::string_view kAtKeys[] = {"xyz", "rpy", "frame"};
constexpr std::string_view kToolShapeKeys[] = {"name", "box", "cylinder", "at", "open"};
constexpr std::string_view kToolAtKeys[] = {"xyz", "rpy"};

Result<double> positive(const Draft& draft, const YAML::Node& node, const std::string& field) {
  PICKPLACE_TRY(const double value, draft.ctx.number(node, field));
  if (!(value > 0)) {
    return draft.ctx.error(node, field, fmt::format("must be > 0, got {:g}", value));
  }
  return value * draft.scale.length;
}

/// box: [x, y, height], each > 0, in the file's unit.
Result<Vector3> readBoxSize(const Draft& draft, const YAML::Node& node, const std::string& field) {
  PICKPLACE_TRY(const auto size, draft.ctx.numbers(node, field, 3));
  for (size_t k = 0; k < 3; ++k) {
    if (!(size[k] > 0)) {
      return draft.ctx.error(node[k], yaml::child(field, k),
                             fmt::format("must be > 0, got {:g}", size[k]));
    }
  }
  return Vector3(size[0], size[1], size[2]) * draft.scale.length;
}

/// cylinder: {radius, height}.
Result<void> readCylinder(const Draft& draft, const YAML::Node& node, const std::string& field,
                          double& radius, double& height) {
  PICKPLACE_CHECK(draft.ctx.checkKeys(node, field, {"radius", "height"}));
  PICKPLACE_TRY(const YAML::Node r, draft.ctx.require(node, "radius", child(field, "radius")));
  PICKPLACE_TRY(radius, positive(draft, r, child(field, "radius")));
  PICKPLACE_TRY(const YAML::Node h, draft.ctx.require(node, "height", child(field, "height")));
  PICKPLACE_TRY(height, positive(draft, h, child(field, "height")));
  return {};
}

/// The one shape key a solid has among `keys`.
Result<std::string> shapeKey(const Draft& draft, const YAML::Node& node, const std::string& field,
                             std::span<const std::string_view> keys) {
  std::string found;
  for (const std::string_view key : keys) {
    if (!node[std::string(key)]) continue;
    if (!found.empty()) {
      return draft.ctx.error(
          node[std::string(key)], child(field, std::string(key)),
          fmt::format("a solid has one shape: '{}' and '{}' both given", found, key));
    }
    found = key;
  }
  if (found.empty()) {
    return draft.ctx.error(node, field,
                           fmt::format("missing its shape: one of {}", fmt::join(keys, ", ")));
  }
  return found;
}

/// An STL (or any mesh assimp reads) relative to the task file's folder (or looked up:
/// TaskReadOptions::mesh_lookup), in the file's unit.
Result<TriangleMesh> readMesh(const Draft& draft, const YAML::Node& node, const std::string& field,
                              const std::string& file) {
  Result<TriangleMesh> mesh = tl::unexpected(Error{});
  if (draft.options.mesh_lookup) {
    mesh = draft.options.mesh_lookup(file);
  } else if (draft.options.opens_no_files) {
    return draft.ctx.error(node, field,
                           "a mesh obstacle is read from a file, and this reader opens no files "
                           "(the studio): use a box, cylinder or sphere");
  } else {
    std::filesystem::path path(file);
    if (path.is_relative() && !draft.options.base_dir.empty()) {
      path = std::filesystem::path(draft.options.base_dir) / path;
    }
    mesh = readMeshFile(path.string());
  }
  if (!mesh) {
    auto refused = draft.ctx.error(node, field, mesh.error().message);
    refused.value().kind = mesh.error().kind;
    return refused;
  }
  for (Vector3& v : mesh->vertices) v *= draft.scale.length;
  return mesh;
}

}  // namespace

Result<void> readObstacles(Draft& draft, const YAML::Node& root) {
  const yaml::Context& ctx = draft.ctx;
  const YAML::Node obstacles = root["obstacles"];
  if (!obstacles) return {};
  PICKPLACE_CHECK(ctx.requireSequence(obstacles, "obstacles"));
  std::map<std::string, int> seen;  // name -> line
  for (size_t i = 0; i < obstacles.size(); ++i) {
    const YAML::Node& node = obstacles[i];
    const std::string field = child("obstacles", i);
    PICKPLACE_CHECK(ctx.requireMap(node, field));
    PICKPLACE_CHECK(ctx.checkKeys(node, field, kObstacleKeys));
    Obstacle obstacle;
    const std::string name_field = child(field, "name");
    PICKPLACE_TRY(const YAML::Node name_node, ctx.require(node, "name", name_field));
    PICKPLACE_TRY(obstacle.name, ctx.string(name_node, name_field));
    if (obstacle.name.empty()) return ctx.error(name_node, name_field, "must not be empty");
    if (const auto it = seen.find(obstacle.name); it != seen.end()) {
      return ctx.error(name_node, name_field,
                       fmt::format("a second obstacle named '{}' (the first is at line {})",
                                   obstacle.name, it->second));
    }
    for (const ObjectSpec& object : draft.objects) {
      if (object.name == obstacle.name) {
        return ctx.error(name_node, name_field,
                         fmt::format("'{}' names an object already: an obstacle needs a name "
                                     "of its own",
                                     obstacle.name));
      }
    }
    seen[obstacle.name] = name_node.Mark().line + 1;
    PICKPLACE_TRY(const std::string shape, shapeKey(draft, node, field, kShapeKeys));
    const YAML::Node shape_node = node[shape];
    const std::string shape_field = child(field, shape);
    if (shape == "box") {
      obstacle.shape = Obstacle::Shape::Box;
      PICKPLACE_TRY(obstacle.size, readBoxSize(draft, shape_node, shape_field));
    } else if (shape == "cylinder") {
      obstacle.shape = Obstacle::Shape::Cylinder;
      PICKPLACE_CHECK(
          readCylinder(draft, shape_node, shape_field, obstacle.radius, obstacle.height));
    } else if (shape == "sphere") {
      obstacle.shape = Obstacle::Shape::Sphere;
      PICKPLACE_CHECK(ctx.checkKeys(shape_node, shape_field, {"radius"}));
      PICKPLACE_TRY(const YAML::Node r,
                    ctx.require(shape_node, "radius", child(shape_field, "radius")));
      PICKPLACE_TRY(obstacle.radius, positive(draft, r, child(shape_field, "radius")));
    } else {
      obstacle.shape = Obstacle::Shape::Mesh;
      PICKPLACE_TRY(obstacle.mesh_file, ctx.string(shape_node, shape_field));
      PICKPLACE_TRY(obstacle.mesh, readMesh(draft, shape_node, shape_field, obstacle.mesh_file));
    }
    const std::string at_field = child(field, "at");
    PICKPLACE_TRY(const YAML::Node at_node, ctx.require(node, "at", at_field));
    // z up by default here: an obstacle stands on its bottom face (not tool-down).
    PICKPLACE_TRY(const ReadPose at,
                  readPose(draft, at_node, at_field, {.keys = kAtKeys, .xyz_required = true}));
    obstacle.X_WO = at.X_W;
    if (const YAML::Node color = node["color"]) {
      PICKPLACE_TRY(obstacle.color, ctx.string(color, child(field, "color")));
    }
    draft.obstacles.push_back(std::move(obstacle));
  }
  return {};
}

Result<ToolGeometry> readToolGeometry(const Draft& draft, const YAML::Node& node,
                                      const std::string& field) {
  const yaml::Context& ctx = draft.ctx;
  PICKPLACE_CHECK(ctx.requireSequence(node, field));
  ToolGeometry tool;
  std::set<std::string> names;
  for (size_t i = 0; i < node.size(); ++i) {
    const YAML::Node& item = node[i];
    const std::string item_field = child(field, i);
    PICKPLACE_CHECK(ctx.requireMap(item, item_field));
    PICKPLACE_CHECK(ctx.checkKeys(item, item_field, kToolShapeKeys));
    ToolShape solid;
    solid.name = fmt::format("tool shape {}", i + 1);
    if (const YAML::Node name = item["name"]) {
      PICKPLACE_TRY(solid.name, ctx.string(name, child(item_field, "name")));
    }
    if (!names.insert(solid.name).second) {
      return ctx.error(item["name"], child(item_field, "name"),
                       fmt::format("a second tool solid named '{}'", solid.name));
    }
    static constexpr std::string_view kToolShapes[] = {"box", "cylinder"};
    PICKPLACE_TRY(const std::string shape, shapeKey(draft, item, item_field, kToolShapes));
    double height = 0;
    if (shape == "box") {
      solid.shape = ToolShape::Shape::Box;
      PICKPLACE_TRY(solid.size, readBoxSize(draft, item["box"], child(item_field, "box")));
      height = solid.size.z();
    } else {
      solid.shape = ToolShape::Shape::Cylinder;
      PICKPLACE_CHECK(readCylinder(draft, item["cylinder"], child(item_field, "cylinder"),
                                   solid.radius, solid.height));
      height = solid.height;
    }
    // `at`: the centre of its bottom face in the flange frame, z along the solid's height.
    Pose X_FB = Pose::Identity();
    if (const YAML::Node at = item["at"]) {
      PICKPLACE_TRY(X_FB, yaml::readXyzRpy(ctx, at, child(item_field, "at"), draft.scale,
                                           {.keys = kToolAtKeys}));
    }
    solid.X_FS = X_FB;
    solid.X_FS.translation() = X_FB * Vector3(0, 0, height / 2);
    if (const YAML::Node open = item["open"]) {
      PICKPLACE_TRY(const auto offset, ctx.numbers(open, child(item_field, "open"), 3));
      solid.open_offset = Vector3(offset[0], offset[1], offset[2]) * draft.scale.length;
    }
    tool.shapes.push_back(std::move(solid));
  }
  return tool;
}

}  // namespace pickplace::task_reader

namespace pickplace {

Result<TriangleMesh> readMeshFile(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    return fail(ErrorKind::Io, fmt::format("no mesh file '{}'", path));
  }
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (scene == nullptr || scene->mNumMeshes == 0) {
    return fail(ErrorKind::Io,
                fmt::format("the mesh '{}' cannot be read: {}", path,
                            scene == nullptr ? importer.GetErrorString() : "it holds no mesh"));
  }
  TriangleMesh mesh;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    const int base = static_cast<int>(mesh.vertices.size());
    for (unsigned v = 0; v < part->mNumVertices; ++v) {
      const aiVector3D& p = part->mVertices[v];
      mesh.vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines of a mesh are no solid
      mesh.triangles.push_back({base + static_cast<int>(face.mIndices[0]),
                                base + static_cast<int>(face.mIndices[1]),
                                base + static_cast<int>(face.mIndices[2])});
    }
  }
  if (mesh.triangles.empty()) {
    return fail(ErrorKind::BadInput, fmt::format("the mesh '{}' has no triangles", path));
  }
  return mesh;
}

}  // namespace pickplace
