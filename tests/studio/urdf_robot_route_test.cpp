// The studio with a URDF start-up robot: /api/robot describes its chain and links, and
// /api/robot/mesh serves the mesh files found at start-up, by number only.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "studio/studio.hpp"

namespace pickplace::studio {
namespace {

using nlohmann::json;

const std::string kUrdf = std::string(PICKPLACE_SOURCE_DIR) + "/tests/data/urdf/arm_fixed.urdf";

const Studio& urdfStudio() {
  static const Studio instance = [] {
    StudioConfig config;
    config.robot = kUrdf;
    auto studio = Studio::create(config);
    if (!studio) throw std::runtime_error(studio.error().message);
    return std::move(*studio);
  }();
  return instance;
}

Response get(const std::string& path, std::map<std::string, std::string> query = {}) {
  Request request;
  request.method = "GET";
  request.path = path;
  request.query = std::move(query);
  return urdfStudio().handle(request);
}

TEST(StudioUrdf, RobotDescribesTheChainAndItsLinks) {
  const Response response = get("/api/robot");
  ASSERT_EQ(response.status, 200) << response.body;
  const json j = json::parse(response.body);
  EXPECT_EQ(j["name"], "arm_fixed");
  EXPECT_EQ(j["convention"], "chain");
  EXPECT_EQ(j["tip_link"], "tool0");
  ASSERT_EQ(j["chain"]["joints"].size(), 6u);
  EXPECT_EQ(j["chain"]["joints"][3]["axis"], json::array({1.0, 0.0, 0.0}));
  EXPECT_EQ(j["ik"]["analytic"], true) << j["ik"];
  // base_link's visual: tetra.stl, found beside the URDF; l2's package:// mesh: not here.
  int found = 0, missing = 0;
  for (const json& link : j["links"]) {
    for (const json& shape : link["visual"]) {
      if (shape["kind"] != "mesh") continue;
      if (shape["mesh"].is_null()) {
        ++missing;
      } else {
        EXPECT_EQ(shape["mesh"], 0);
        EXPECT_EQ(link["name"], "base_link");
        ++found;
      }
    }
  }
  EXPECT_EQ(found, 1);
  EXPECT_EQ(missing, 1);
}

TEST(StudioUrdf, MeshRouteServesTheFoundFilesByNumber) {
  const Response mesh = get("/api/robot/mesh", {{"index", "0"}});
  ASSERT_EQ(mesh.status, 200) << mesh.body;
  EXPECT_EQ(mesh.content_type, "model/stl");
  std::ifstream in(std::string(PICKPLACE_SOURCE_DIR) + "/tests/data/urdf/meshes/tetra.stl",
                   std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  EXPECT_EQ(mesh.body, bytes.str());
  EXPECT_EQ(get("/api/robot/mesh", {{"index", "1"}}).status, 404);
  EXPECT_EQ(get("/api/robot/mesh").status, 400);
  EXPECT_EQ(get("/api/robot/mesh", {{"index", "../../etc/passwd"}}).status, 400);
}

}  // namespace
}  // namespace pickplace::studio
