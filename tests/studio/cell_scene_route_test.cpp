// The cell in the studio's answers (docs/studio.md): POST /api/plan's scene carries the
// obstacles as drawable geometry (kind, size, pose, colour; a mesh's triangles, read at start-up
// only), the plan's collisions and clearance; a colliding plan (planning.avoid_collisions: false)
// is answered with its path, "collides" and the contacts; a request never opens a mesh file.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "default_studio.hpp"
#include "studio/studio.hpp"

namespace pickplace::studio {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

Response post(const Studio& studio, const std::string& path, const std::string& body) {
  Request request;
  request.method = "POST";
  request.path = path;
  request.body = body;
  return studio.handle(request);
}

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

const fs::path kSource = PICKPLACE_SOURCE_DIR;

TEST(CellSceneRoute, PostCellObstacleIsDrawableInMetres) {
  const Response r =
      post(test::defaultStudio(), "/api/plan", readText(kSource / "examples/post_cell.yaml"));
  ASSERT_EQ(r.status, 200) << r.body.substr(0, 400);
  const json j = json::parse(r.body);
  ASSERT_EQ(j["scene"]["obstacles"].size(), 1u) << j["scene"];
  const json& post_json = j["scene"]["obstacles"][0];
  EXPECT_EQ(post_json["name"], "post");
  EXPECT_EQ(post_json["shape"], "box");
  EXPECT_TRUE(post_json["color"].is_null());
  // box: [30, 30, 60] mm at (120, 120, -20) mm: the bottom face's centre, z up.
  EXPECT_NEAR(post_json["size"][0].get<double>(), 0.030, 1e-12);
  EXPECT_NEAR(post_json["size"][2].get<double>(), 0.060, 1e-12);
  EXPECT_NEAR(post_json["matrix"][0][3].get<double>(), 0.120, 1e-12);
  EXPECT_NEAR(post_json["matrix"][1][3].get<double>(), 0.120, 1e-12);
  EXPECT_NEAR(post_json["matrix"][2][3].get<double>(), -0.020, 1e-12);
  EXPECT_NEAR(post_json["matrix"][2][2].get<double>(), 1.0, 1e-12);
  EXPECT_FALSE(j["collides"].get<bool>());
  EXPECT_TRUE(j["collisions"].empty());
  ASSERT_TRUE(j["clearance_m"].is_number());
  EXPECT_GT(j["clearance_m"].get<double>(), 0);
}

/// The post cell with its post 120 mm high: in the way of the joint move above it.
std::string tallPostCell() {
  std::string task = readText(kSource / "examples/post_cell.yaml");
  const std::string box = "box: [30, 30, 60]";
  task.replace(task.find(box), box.size(), "box: [30, 30, 120]");
  return task;
}

TEST(CellSceneRoute, TallPostIsRoutedAround) {
  const Response r = post(test::defaultStudio(), "/api/plan", tallPostCell());
  ASSERT_EQ(r.status, 200) << r.body.substr(0, 400);
  const json j = json::parse(r.body);
  EXPECT_FALSE(j["collides"].get<bool>());
  EXPECT_TRUE(j["collisions"].empty());
  bool routed = false;
  for (const json& stage : j["stages"]) {
    if (!stage.contains("routed")) continue;
    for (const json& name : stage["routed"]["around"]) routed = routed || name == "post";
  }
  EXPECT_TRUE(routed) << j["stages"];
}

TEST(CellSceneRoute, ShapesAndColoursOfEveryKind) {
  const std::string task = R"(
units: {length: mm, angle: deg}
table: {z: -20}
objects: [{name: cube, size: [20, 20, 20], at: {xyz: [170, 0, 0], rpy: [180, 0, 0]}}]
obstacles:
  - {name: pillar, cylinder: {radius: 15, height: 80}, at: {xyz: [-150, -150, -20]}, color: "#ff8800"}
  - {name: ball, sphere: {radius: 20}, at: {xyz: [-200, 100, 150], rpy: [0, 0, 90]}}
tasks: [{pick: cube, place: {xyz: [0, 170, 0], rpy: [180, 0, 0]}, approach: 50}]
)";
  const Response r = post(test::defaultStudio(), "/api/plan", task);
  ASSERT_EQ(r.status, 200) << r.body.substr(0, 400);
  const json obstacles = json::parse(r.body)["scene"]["obstacles"];
  ASSERT_EQ(obstacles.size(), 2u);
  EXPECT_EQ(obstacles[0]["shape"], "cylinder");
  EXPECT_EQ(obstacles[0]["color"], "#ff8800");
  EXPECT_NEAR(obstacles[0]["radius"].get<double>(), 0.015, 1e-12);
  EXPECT_NEAR(obstacles[0]["height"].get<double>(), 0.080, 1e-12);
  EXPECT_EQ(obstacles[1]["shape"], "sphere");
  EXPECT_NEAR(obstacles[1]["radius"].get<double>(), 0.020, 1e-12);
  EXPECT_NEAR(obstacles[1]["matrix"][2][3].get<double>(), 0.150, 1e-12);
  // rpy [0, 0, 90] deg: x along +y.
  EXPECT_NEAR(obstacles[1]["matrix"][1][0].get<double>(), 1.0, 1e-12);
}

TEST(CellSceneRoute, ObstacleErrorBelongsToItsBoxInTheForm) {
  std::string task = readText(kSource / "examples/post_cell.yaml");
  const std::string box = "box: [30, 30, 60]";
  task.replace(task.find(box), box.size(), "box: [30, -5, 60]");
  const Response r = post(test::defaultStudio(), "/api/plan", task);
  ASSERT_EQ(r.status, 422) << r.body.substr(0, 300);
  const json j = json::parse(r.body);
  EXPECT_EQ(j["section"], "obstacles.0") << j;
  EXPECT_EQ(j["location"]["field"], "obstacles[0].box[1]") << j;
}

TEST(CellSceneRoute, CollidingPlanIsAnsweredWithItsPathAndContacts) {
  const std::string task = tallPostCell() + "planning: {avoid_collisions: false}\n";
  const Response r = post(test::defaultStudio(), "/api/plan", task);
  ASSERT_EQ(r.status, 200) << r.body.substr(0, 400);
  const json j = json::parse(r.body);
  EXPECT_TRUE(j["collides"].get<bool>());
  ASSERT_TRUE(j["collision"].is_object());
  EXPECT_EQ(j["collision"]["kind"], "collision");
  EXPECT_NE(j["collision"]["message"].get<std::string>().find("post"), std::string::npos)
      << j["collision"];
  ASSERT_FALSE(j["collisions"].empty());
  bool post_hit = false;
  for (const json& c : j["collisions"]) {
    post_hit = post_hit || c["obstacle"] == "post";
    EXPECT_GE(c["t_s"].get<double>(), 0);
    EXPECT_LE(c["t_s"].get<double>(), j["cycle_time_s"].get<double>());
    EXPECT_GT(c["depth_m"].get<double>(), 0);
    EXPECT_LE(c["first_t_s"].get<double>(), c["t_s"].get<double>());
    EXPECT_LE(c["t_s"].get<double>(), c["last_t_s"].get<double>());
  }
  EXPECT_TRUE(post_hit) << j["collisions"];
  EXPECT_EQ(j["clearance_m"], 0.0);
  EXPECT_GT(j["samples"]["t"].size(), 10u);
  // The export of a colliding plan still refuses (only the page's plan keeps it).
  EXPECT_EQ(post(test::defaultStudio(), "/api/plan/csv", task).status, 422);
}

TEST(CellSceneRoute, SimulateReportsContactsAsViolations) {
  const std::string task = tallPostCell() + "planning: {avoid_collisions: false}\n";
  const Response r = post(test::defaultStudio(), "/api/simulate", task);
  ASSERT_EQ(r.status, 200) << r.body.substr(0, 400);
  const json j = json::parse(r.body);
  EXPECT_FALSE(j["ok"].get<bool>());
  EXPECT_FALSE(j["run"]["violations"].empty());
}

/// A task with a mesh obstacle beside its STL, in a folder of its own.
struct MeshCell {
  fs::path dir = fs::temp_directory_path() / fmt::format("pp_mesh_cell_{}", ::getpid());
  MeshCell() {
    fs::create_directories(dir);
    fs::copy_file(kSource / "tests/data/urdf/meshes/tetra.stl", dir / "jig.stl",
                  fs::copy_options::overwrite_existing);
    std::ofstream(dir / "cell.yaml") << R"(units: {length: mm, angle: deg}
table: {z: -20}
objects: [{name: cube, size: [20, 20, 20], at: {xyz: [170, 0, 0], rpy: [180, 0, 0]}}]
obstacles:
  - {name: jig, mesh: jig.stl, at: {xyz: [-150, -150, -20]}}
tasks: [{pick: cube, place: {xyz: [0, 170, 0], rpy: [180, 0, 0]}, approach: 50}]
)";
  }
  ~MeshCell() { fs::remove_all(dir); }
};

TEST(CellSceneRoute, MeshOfTheStartupTaskIsServedAsTriangles) {
  const MeshCell cell;
  StudioConfig config;
  config.task_file = (cell.dir / "cell.yaml").string();
  auto studio = Studio::create(config);
  ASSERT_TRUE(studio) << studio.error().message;
  const std::string task = readText(cell.dir / "cell.yaml");
  const Response r = post(*studio, "/api/plan", task);
  ASSERT_EQ(r.status, 200) << r.body.substr(0, 400);
  const json jig = json::parse(r.body)["scene"]["obstacles"][0];
  EXPECT_EQ(jig["shape"], "mesh");
  EXPECT_EQ(jig["mesh"], "jig.stl");
  ASSERT_FALSE(jig["triangles"].empty());
  for (const json& t : jig["triangles"]) {
    for (const json& i : t) EXPECT_LT(i.get<std::size_t>(), jig["vertices"].size());
  }
  // The file is read once: a request that names it later, when it is gone, still plans.
  fs::remove(cell.dir / "jig.stl");
  EXPECT_EQ(post(*studio, "/api/plan", task).status, 200);
  // Another name, or a path out of the folder, is refused without opening anything.
  for (const std::string other : {"other.stl", "/etc/passwd", "../jig.stl"}) {
    std::string named = task;
    named.replace(named.find("jig.stl"), 7, other);
    const Response refused = post(*studio, "/api/plan", named);
    EXPECT_EQ(refused.status, 422) << other;
    EXPECT_NE(refused.body.find("start-up"), std::string::npos) << refused.body;
  }
}

TEST(CellSceneRoute, DefaultStudioOpensNoMeshFile) {
  const MeshCell cell;
  // The default studio was started without the task: the mesh is not one it read.
  const Response r = post(test::defaultStudio(), "/api/plan", readText(cell.dir / "cell.yaml"));
  EXPECT_EQ(r.status, 422) << r.body.substr(0, 300);
  EXPECT_NE(r.body.find("obstacles[0].mesh"), std::string::npos) << r.body.substr(0, 300);
}

}  // namespace
}  // namespace pickplace::studio
