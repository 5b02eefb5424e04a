// POST /api/export: the route gives the library's export of the task body (formats/export.hpp,
// tested against the plan in tests/unit/export_test.cpp), as a download, with its errors.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "pickplace/formats/export.hpp"
#include "pickplace/formats/task_file.hpp"
#include "studio/studio.hpp"

namespace pickplace::studio {
namespace {

const Studio& studio() {
  static const Studio instance = *Studio::create(StudioConfig{});
  return instance;
}

Response post(const std::string& body, std::map<std::string, std::string> query,
              const std::string& method = "POST") {
  Request request;
  request.method = method;
  request.path = "/api/export";
  request.body = body;
  request.query = std::move(query);
  return studio().handle(request);
}

/// The library's export of the same task, to compare the route's answer with.
ExportedProgram libraryExport(const std::string& yaml, ExportFormat format,
                              const std::string& name = "pickplace") {
  auto plan = planTaskText(yaml, "<request>");
  if (!plan) throw std::runtime_error(plan.error().message);
  auto exported = exportProgram(*plan, format, {.program_name = name});
  if (!exported) throw std::runtime_error(exported.error().message);
  return *exported;
}

void expectError(const Response& response, int status, const std::string& fragment) {
  EXPECT_EQ(response.status, status) << response.body;
  EXPECT_EQ(response.content_type, "application/json");
  const auto j = nlohmann::json::parse(response.body);
  EXPECT_NE(j["error"].get<std::string>().find(fragment), std::string::npos) << j["error"];
}

TEST(StudioExport, EveryFormatIsTheLibrarysExportOfTheBody) {
  for (const auto name : kExportFormatNames) {
    SCOPED_TRACE(std::string(name));
    const ExportFormat format = *parseExportFormat(name);
    const Response response = post("", {{"format", std::string(name)}});
    ASSERT_EQ(response.status, 200) << response.body.substr(0, 300);
    const ExportedProgram expected = libraryExport("", format);
    EXPECT_EQ(response.body, expected.files[0].text);
    EXPECT_EQ(response.content_type, format == ExportFormat::JointTrajectory
                                         ? "application/json"
                                         : "text/plain; charset=utf-8");
    EXPECT_EQ(response.headers.at("Content-Disposition"),
              "attachment; filename=\"pickplace" + expected.files[0].extension + "\"");
    EXPECT_EQ(response.headers.at("X-Pickplace-Convention"), "unknown");
    EXPECT_NE(response.headers.at("X-Pickplace-Note").find("robot seed6r has no known"),
              std::string::npos);
  }
  const Response text = post("", {{"format", "urscript"}});
  EXPECT_TRUE(text.body.starts_with("def pickplace():\n"));
  EXPECT_NE(text.body.find("movej(["), std::string::npos);
  EXPECT_NE(text.body.find("movel(p["), std::string::npos);
  EXPECT_NE(text.body.find("set_digital_out(0, True)"), std::string::npos);
}

TEST(StudioExport, KrlGivesTheSrcOrTheDatNamedAsAsked) {
  const ExportedProgram expected = libraryExport("", ExportFormat::Krl, "cell");
  const Response src = post("", {{"format", "krl"}, {"name", "cell"}});
  ASSERT_EQ(src.status, 200) << src.body;
  EXPECT_EQ(src.body, expected.files[0].text);
  EXPECT_EQ(src.headers.at("Content-Disposition"), "attachment; filename=\"cell.src\"");
  const Response dat = post("", {{"format", "krl"}, {"name", "cell"}, {"part", "dat"}});
  ASSERT_EQ(dat.status, 200) << dat.body;
  EXPECT_EQ(dat.body, expected.files[1].text);
  EXPECT_EQ(dat.headers.at("Content-Disposition"), "attachment; filename=\"cell.dat\"");
  expectError(post("", {{"format", "krl"}, {"part", "sub"}}), 400, "part: 'sub'");
  expectError(post("", {{"format", "urscript"}, {"part", "dat"}}), 400, "part: 'dat'");
  expectError(post("", {{"format", "krl"}, {"name", "my-cell"}}), 400,
              "'my-cell' cannot name a KRL program");
}

TEST(StudioExport, AKnownConventionAndATaskInTheBody) {
  const std::string ur5 = R"(robot: ur5
units: {length: mm, angle: deg}
home: [0, -90, 90, -90, -90, 0]
objects: [{name: box, size: [40, 40, 40], at: {xyz: [-400, -150, 50]}}]
tasks: [{pick: box, place: {xyz: [-400, 150, 50]}, approach: 80}]
io: {gripper_close: 5}
)";
  const Response response = post(ur5, {{"format", "urscript"}});
  ASSERT_EQ(response.status, 200) << response.body;
  EXPECT_EQ(response.body, libraryExport(ur5, ExportFormat::Urscript).files[0].text);
  EXPECT_EQ(response.headers.at("X-Pickplace-Convention"), "known");
  EXPECT_EQ(response.headers.count("X-Pickplace-Note"), 0u);
  EXPECT_NE(response.body.find("set_digital_out(5, True)"), std::string::npos);
}

TEST(StudioExport, BadRequests) {
  expectError(post("", {{"format", "gcode"}}), 400,
              "'gcode' is not an export format; the formats are urscript, rapid, krl, "
              "jointtrajectory");
  expectError(post("", {}), 400, "format: '' is not an export format");
  const Response get = post("", {{"format", "urscript"}}, "GET");
  EXPECT_EQ(get.status, 405);
  EXPECT_EQ(get.headers.at("Allow"), "POST");
  // A plan that fails: 422 with the stage, as POST /api/plan answers.
  const std::string far = R"(robot: seed6r
units: {length: mm, angle: deg}
objects: [{name: cube, size: [20, 20, 20], at: {xyz: [900, 0, 0]}}]
tasks: [{pick: cube, place: {xyz: [0, 170, 0]}}]
)";
  const Response failed = post(far, {{"format", "rapid"}});
  EXPECT_EQ(failed.status, 422) << failed.body;
  EXPECT_EQ(nlohmann::json::parse(failed.body)["stage"], 0);
  // An output the controller does not have.
  const std::string io = std::string(defaultTaskYaml()) + "io: {gripper_close: 9}\n";
  expectError(post(io, {{"format", "urscript"}}), 400, "io.gripper_close");
  // A name that would break the header is not written into it.
  const Response odd = post("", {{"format", "urscript"}, {"name", "a\"b\r\nX: y"}});
  ASSERT_EQ(odd.status, 200);
  EXPECT_EQ(odd.headers.at("Content-Disposition"), "attachment; filename=\"a_b__X__y.script\"");
}

}  // namespace
}  // namespace pickplace::studio
