// The kinematic diagram agrees with the model: every frame origin and axis is drawn where FK
// and the view's projection put it, for every view, several robots and random configurations.
#include "pickplace/viz/diagram.hpp"

#include <gtest/gtest.h>

#include <map>
#include <optional>
#include <random>
#include <regex>
#include <string>

#include "pickplace/core/units.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/viz/svg_writer.hpp"
#include "test_helpers.hpp"

namespace pickplace {
namespace {

using Attributes = std::map<std::string, std::string>;

Attributes attributesOf(const std::string& tag) {
  Attributes attrs;
  static const std::regex kAttr(R"re(([A-Za-z_:][-\w:.]*)="([^"]*)")re");
  for (auto it = std::sregex_iterator(tag.begin(), tag.end(), kAttr); it != std::sregex_iterator();
       ++it) {
    attrs[(*it)[1].str()] = (*it)[2].str();
  }
  return attrs;
}

/// The text of the group <g id="ID" ...> ... </g> (groups of frames are not nested).
std::optional<std::string> groupText(const std::string& svg, const std::string& id) {
  const size_t start = svg.find("<g id=\"" + id + "\"");
  if (start == std::string::npos) return std::nullopt;
  const size_t end = svg.find("</g>", start);
  return svg.substr(start, end - start);
}

/// Every element <TAG .../> in `text` with its attributes.
std::vector<Attributes> elements(const std::string& text, const std::string& tag) {
  std::vector<Attributes> out;
  const std::regex element("<" + tag + R"re(\s([^>]*)/>)re");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), element);
       it != std::sregex_iterator(); ++it) {
    out.push_back(attributesOf((*it)[1].str()));
  }
  return out;
}

double num(const Attributes& a, const std::string& key) {
  const auto it = a.find(key);
  if (it == a.end()) throw std::runtime_error("attribute " + key + " missing");
  return std::stod(it->second);
}

constexpr double kPx = 0.006;  // the writer rounds to 0.01 px

void checkDiagram(const RobotModel& model, const JointVector& q, DiagramView view) {
  SCOPED_TRACE(model.name() + " " + std::string(diagramViewName(view)));
  DiagramOptions options;
  options.view = view;
  const Diagram diagram = kinematicDiagram(model, q, options);
  const LinkFrames frames = linkFrames(model, q);
  const ViewProjection& P = diagram.layout.projection;
  for (int k = 0; k < kDof + 2; ++k) {
    const std::string id = k == kDof + 1 ? "frame-tcp" : "frame-" + std::to_string(k);
    SCOPED_TRACE(id);
    const auto group = groupText(diagram.svg, id);
    ASSERT_TRUE(group.has_value());
    const Pose& X = frames.X_W[static_cast<size_t>(k)];
    // The origin: the world point through the projection, independently of the layout's
    // helper: svg = origin_px + scale * (right . p, -(up . p)).
    const Vector3 p = X.translation();
    const double ex = diagram.layout.origin_px.x() + diagram.layout.scale * P.right.dot(p);
    const double ey = diagram.layout.origin_px.y() - diagram.layout.scale * P.up.dot(p);
    std::optional<Attributes> origin;
    for (const Attributes& c : elements(*group, "circle")) {
      if (c.contains("class") && c.at("class") == "origin") origin = c;
    }
    ASSERT_TRUE(origin.has_value());
    EXPECT_NEAR(num(*origin, "cx"), ex, kPx);
    EXPECT_NEAR(num(*origin, "cy"), ey, kPx);
    EXPECT_GE(ex, 0);
    EXPECT_LE(ex, options.width);
    EXPECT_GE(ey, 0);
    EXPECT_LE(ey, options.height);
    // Each axis: a line from the origin along the projected unit vector (red x, green y, blue z).
    const char* names[3] = {"axis-x", "axis-y", "axis-z"};
    const char* colours[3] = {"#d62728", "#2ca02c", "#1f77b4"};
    for (int c = 0; c < 3; ++c) {
      std::optional<Attributes> line;
      for (const Attributes& l : elements(*group, "line")) {
        if (l.contains("class") && l.at("class") == names[c]) line = l;
      }
      ASSERT_TRUE(line.has_value()) << names[c];
      EXPECT_EQ(line->at("stroke"), colours[c]);
      EXPECT_NEAR(num(*line, "x1"), ex, kPx);
      EXPECT_NEAR(num(*line, "y1"), ey, kPx);
      const Vector3 axis = X.linear().col(c);
      const Eigen::Vector2d expected(P.right.dot(axis), -P.up.dot(axis));
      const Eigen::Vector2d drawn(num(*line, "x2") - num(*line, "x1"),
                                  num(*line, "y2") - num(*line, "y1"));
      if (expected.norm() > 0.2 && drawn.norm() > 5) {
        // Same direction: the 2-D cross product vanishes to the rounding of the end points.
        const double cross = expected.x() * drawn.y() - expected.y() * drawn.x();
        EXPECT_NEAR(cross / (expected.norm() * drawn.norm()), 0.0, 2 * kPx / drawn.norm() + 1e-9);
        EXPECT_GT(expected.dot(drawn), 0);
      }
    }
  }
}

TEST(Diagram, FrameOriginsAndAxesWhereFkPutsThem) {
  std::mt19937_64 rng(20261212);
  for (const char* name : {"seed6r", "puma560", "ur5"}) {
    const RobotModel model = test::robot(name);
    std::vector<JointVector> configurations = {model.home()};
    for (int i = 0; i < 4; ++i) configurations.push_back(test::randomConfiguration(model, rng));
    for (const JointVector& q : configurations) {
      for (DiagramView view :
           {DiagramView::Iso, DiagramView::Front, DiagramView::Side, DiagramView::Top}) {
        checkDiagram(model, q, view);
      }
    }
  }
}

TEST(Diagram, ViewsAreOrthonormalRightHandedAndAsDocumented) {
  // front: the camera on +x; side: on -y; top: above with x right and y up (as the studio).
  const ViewProjection front = ViewProjection::of(DiagramView::Front);
  EXPECT_TRUE(front.right.isApprox(Vector3::UnitY()));
  EXPECT_TRUE(front.up.isApprox(Vector3::UnitZ()));
  EXPECT_TRUE(front.toward_viewer.isApprox(Vector3::UnitX()));
  const ViewProjection side = ViewProjection::of(DiagramView::Side);
  EXPECT_TRUE(side.right.isApprox(Vector3::UnitX()));
  EXPECT_TRUE(side.up.isApprox(Vector3::UnitZ()));
  EXPECT_TRUE(side.toward_viewer.isApprox(-Vector3::UnitY()));
  const ViewProjection top = ViewProjection::of(DiagramView::Top);
  EXPECT_TRUE(top.right.isApprox(Vector3::UnitX()));
  EXPECT_TRUE(top.up.isApprox(Vector3::UnitY()));
  EXPECT_TRUE(top.toward_viewer.isApprox(Vector3::UnitZ()));
  const ViewProjection iso = ViewProjection::of(DiagramView::Iso);
  EXPECT_TRUE(iso.toward_viewer.isApprox(Vector3(1, -1, 1).normalized()));
  // Isometric: the three world axes are foreshortened equally, sqrt(2/3).
  for (int c = 0; c < 3; ++c) {
    const Vector3 e = Vector3::Unit(c);
    EXPECT_NEAR(iso.project(e).norm(), std::sqrt(2.0 / 3.0), 1e-12) << c;
  }
  for (const ViewProjection& P : {front, side, top, iso}) {
    EXPECT_NEAR(P.right.norm(), 1, 1e-12);
    EXPECT_NEAR(P.up.norm(), 1, 1e-12);
    EXPECT_NEAR(P.right.dot(P.up), 0, 1e-12);
    EXPECT_TRUE(P.right.cross(P.up).isApprox(P.toward_viewer, 1e-12));
  }
}

TEST(Diagram, SideViewOfSeed6rHomeIsToScale) {
  // At home the upper arm is vertical: frames 2 and 3 are 150 mm apart in z, and the flange is
  // 90 mm in +x from the wrist centre: the page distances must be those lengths times scale.
  const RobotModel model = test::robot("seed6r");
  DiagramOptions options;
  options.view = DiagramView::Side;
  const Diagram d = kinematicDiagram(model, JointVector::Zero(), options);
  auto origin = [&](const std::string& id) {
    const auto group = groupText(d.svg, id);
    for (const Attributes& c : elements(*group, "circle"))
      if (c.contains("class") && c.at("class") == "origin")
        return Eigen::Vector2d(num(c, "cx"), num(c, "cy"));
    throw std::runtime_error("no origin in " + id);
  };
  const Eigen::Vector2d o2 = origin("frame-2"), o3 = origin("frame-3"), o5 = origin("frame-5"),
                        o6 = origin("frame-6");
  EXPECT_NEAR(o2.x(), o3.x(), 2 * kPx);
  EXPECT_NEAR((o2.y() - o3.y()) / d.layout.scale, 0.150, 2 * kPx / d.layout.scale);
  EXPECT_NEAR(o5.y(), o6.y(), 2 * kPx);
  EXPECT_NEAR((o6.x() - o5.x()) / d.layout.scale, 0.090, 2 * kPx / d.layout.scale);
}

TEST(Diagram, LabelsTableAndDimensions) {
  const RobotModel model = test::robot("seed6r");
  const std::string svg = kinematicDiagram(model, JointVector::Zero()).svg;
  for (const char* label : {"{0}", "{1} {2}", "{3}", "{4} {5}", "{6} TCP"}) {
    EXPECT_NE(svg.find(std::string(">") + label + "</text>"), std::string::npos) << label;
  }
  // The DH rows in mm and degrees, and the segments as dimension annotations.
  const auto row4 = groupText(svg, "dh-row-4");
  ASSERT_TRUE(row4.has_value());
  for (const char* cell : {">4<", ">−90<", ">70<", ">130<", ">q₄<"}) {
    EXPECT_NE(row4->find(cell), std::string::npos) << cell;
  }
  const auto row2 = groupText(svg, "dh-row-2");
  EXPECT_NE(row2->find("q₂ − 90°"), std::string::npos);
  for (const char* dim : {"d₁ = 60", "a₂ = 150", "a₃ = 70", "d₄ = 130", "d₆ = 90"}) {
    EXPECT_NE(svg.find(dim), std::string::npos) << dim;
  }
  EXPECT_NE(svg.find("x 20   y 0   z 340  mm"), std::string::npos);
  EXPECT_NE(svg.find("lengths in mm, angles in degrees"), std::string::npos);
  EXPECT_EQ(svg.find("outside the joint limits"), std::string::npos);
  // Six joint cylinders.
  for (int j = 1; j <= kDof; ++j) {
    EXPECT_NE(svg.find("id=\"joint-" + std::to_string(j) + "\""), std::string::npos) << j;
  }
}

TEST(Diagram, MarksConfigurationsOutsideTheLimits) {
  const RobotModel model = test::robot("seed6r");
  JointVector q = JointVector::Zero();
  q[1] = 4.0;  // beyond +180 deg
  EXPECT_NE(kinematicDiagram(model, q).svg.find("outside the joint limits"), std::string::npos);
}

TEST(Diagram, TitleIsEscaped) {
  DiagramOptions options;
  options.title = "a < b & \"c\"";
  const std::string svg = kinematicDiagram(test::robot("seed6r"), JointVector::Zero(), options).svg;
  EXPECT_NE(svg.find("<title>a &lt; b &amp; &quot;c&quot;</title>"), std::string::npos);
  EXPECT_EQ(svg.find("a < b"), std::string::npos);
}

TEST(Diagram, ParsesViewNames) {
  for (DiagramView v :
       {DiagramView::Iso, DiagramView::Front, DiagramView::Side, DiagramView::Top}) {
    auto parsed = parseDiagramView(diagramViewName(v));
    ASSERT_TRUE(parsed.has_value());
    EXPECT_EQ(*parsed, v);
  }
  auto bad = parseDiagramView("back");
  ASSERT_FALSE(bad.has_value());
  EXPECT_NE(bad.error().message.find("'back'"), std::string::npos);
}

TEST(SvgWriter, EscapesTextAndAttributes) {
  EXPECT_EQ(escapeXml("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;");
  SvgWriter svg(100, 50, "t");
  svg.text({1, 2}, "x < y & z", {{"data-note", "say \"hi\""}});
  const std::string out = svg.str();
  EXPECT_NE(out.find(R"(<text x="1" y="2" data-note="say &quot;hi&quot;">x &lt; y &amp; z</text>)"),
            std::string::npos)
      << out;
}

TEST(SvgWriter, NumbersAndStructure) {
  EXPECT_EQ(svgNumber(1.5), "1.5");
  EXPECT_EQ(svgNumber(2.0), "2");
  EXPECT_EQ(svgNumber(-0.001), "0");
  EXPECT_EQ(svgNumber(-12.345), "-12.35");
  EXPECT_EQ(svgNumber(0.125, 3), "0.125");
  SvgWriter svg(200, 100, "doc");
  svg.beginGroup({{"id", "outer"}});
  svg.beginGroup({{"id", "inner"}});
  svg.circle({10, 20}, 3);
  // Groups left open are closed by str(), innermost first.
  const std::string out = svg.str();
  EXPECT_EQ(out.rfind("<?xml", 0), 0u);
  EXPECT_NE(out.find(R"(<svg xmlns="http://www.w3.org/2000/svg" width="200" height="100")"),
            std::string::npos);
  EXPECT_NE(out.find(R"(<circle cx="10" cy="20" r="3"/>)"), std::string::npos);
  const size_t inner_close = out.find("</g>"), outer_close = out.find("</g>", inner_close + 1);
  ASSERT_NE(outer_close, std::string::npos);
  EXPECT_LT(outer_close, out.find("</svg>"));
}

}  // namespace
}  // namespace pickplace
