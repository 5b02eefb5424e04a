// A robot written out as URDF: its chain (a DH model's converted one) as links link_0 (the
// base frame) .. link_6, the flange and the TCP as fixed joints, the base frame as a fixed joint
// from `world`; visuals from the model's link geometry where it has some, otherwise a cylinder
// along every link. Numbers with 17 significant digits: read back, FK agrees to rounding.
#include <fmt/format.h>

#include <cmath>

#include "pickplace/core/rotation.hpp"
#include "pickplace/core/text.hpp"
#include "pickplace/formats/urdf_file.hpp"

namespace pickplace {
namespace {

std::string number(double v) {
  if (v == 0) return "0";  // also -0
  return fmt::format("{:.17g}", v);
}

std::string origin(const Pose& X) {
  const Rpy rpy = rpyFromRotation(X.linear());
  const Vector3 p = X.translation();
  return fmt::format(R"(<origin xyz="{} {} {}" rpy="{} {} {}"/>)", number(p.x()), number(p.y()),
                     number(p.z()), number(rpy.roll), number(rpy.pitch), number(rpy.yaw));
}

/// A cylinder from the frame's origin to `to` (both in the link's frame), as a visual.
std::string segmentVisual(const Vector3& to, double radius) {
  const double length = to.norm();
  if (length < 1e-6) return "";
  Pose X = Pose::Identity();
  X.translation() = to / 2;
  X.linear() = Quaternion::FromTwoVectors(Vector3::UnitZ(), to / length).toRotationMatrix();
  return fmt::format(
      "    <visual>\n      {}\n      <geometry><cylinder radius=\"{}\" length=\"{}\"/></geometry>\n"
      "      <material name=\"link\"/>\n    </visual>\n",
      origin(X), number(radius), number(length));
}

std::string shapeGeometry(const LinkShape& shape) {
  switch (shape.kind) {
    case LinkShape::Kind::Box:
      return fmt::format(R"(<box size="{} {} {}"/>)", number(shape.size.x()),
                         number(shape.size.y()), number(shape.size.z()));
    case LinkShape::Kind::Cylinder:
      return fmt::format(R"(<cylinder radius="{}" length="{}"/>)", number(shape.radius),
                         number(shape.length));
    case LinkShape::Kind::Sphere:
      return fmt::format(R"(<sphere radius="{}"/>)", number(shape.radius));
    case LinkShape::Kind::Mesh:
      return fmt::format(R"(<mesh filename="{}" scale="{} {} {}"/>)",
                         escapeXml(shape.mesh_path.empty() ? shape.mesh_uri : shape.mesh_path),
                         number(shape.scale.x()), number(shape.scale.y()), number(shape.scale.z()));
  }
  return "";
}

/// The model's own geometry of every link on chain frame `frame`, in that frame.
std::string ownGeometry(const RobotModel& model, int frame) {
  std::string out;
  for (const LinkGeometry& link : model.spec().links) {
    if (link.frame != frame) continue;
    for (const auto& [tag, shapes] :
         {std::pair{"visual", &link.visual}, std::pair{"collision", &link.collision}}) {
      for (const LinkShape& shape : *shapes) {
        out += fmt::format("    <{}>\n      {}\n      <geometry>{}</geometry>\n    </{}>\n", tag,
                           origin(link.X_frame_link * shape.origin), shapeGeometry(shape), tag);
      }
    }
  }
  return out;
}

}  // namespace

std::string robotToUrdf(const RobotModel& model) {
  const double radius = 0.03 * std::max(model.chainLength(), 0.1);  // the studio's link radius
  const bool own = !model.spec().links.empty();
  std::string out = fmt::format(
      "<?xml version=\"1.0\"?>\n<!-- {} written by pickplace robot export: links link_0 (the "
      "base frame) to link_6 (joint 6), flange, tcp; lengths in m, angles in rad. Acceleration "
      "and jerk limits are in the .limits.yaml file beside it. -->\n<robot name=\"{}\">\n"
      "  <material name=\"link\"><color rgba=\"0.75 0.75 0.78 1\"/></material>\n"
      "  <link name=\"world\"/>\n",
      escapeXml(model.name()), escapeXml(model.name()));
  const auto linkName = [](int frame) { return fmt::format("link_{}", frame); };
  for (int frame = 0; frame <= kDof; ++frame) {
    // Frame k holds the piece up to joint k + 1's origin (the flange for joint 6).
    const Vector3 next = frame < kDof ? Vector3(model.chainJoint(frame).origin.translation())
                                      : Vector3(model.flangeInLastJoint().translation());
    std::string body = own ? (frame < kDof ? ownGeometry(model, frame) : "")
                           : segmentVisual(next, frame == kDof ? 0.6 * radius : radius);
    out += body.empty() ? fmt::format("  <link name=\"{}\"/>\n", linkName(frame))
                        : fmt::format("  <link name=\"{}\">\n{}  </link>\n", linkName(frame), body);
  }
  const std::string flange_body = own ? ownGeometry(model, kDof) : "";
  out += flange_body.empty() ? "  <link name=\"flange\"/>\n"
                             : fmt::format("  <link name=\"flange\">\n{}  </link>\n", flange_body);
  out += "  <link name=\"tcp\"/>\n";
  out += fmt::format(
      "  <joint name=\"base\" type=\"fixed\">\n    <parent link=\"world\"/>\n    <child "
      "link=\"link_0\"/>\n    {}\n  </joint>\n",
      origin(model.baseFrame()));
  for (int i = 0; i < kDof; ++i) {
    const JointSpec& joint = model.joint(i);
    const ChainJoint& chain = joint.chain;
    const JointLimits& limits = joint.limits;
    out += fmt::format(
        "  <joint name=\"{}\" type=\"{}\">\n    <parent link=\"{}\"/>\n    <child link=\"{}\"/>\n"
        "    {}\n    <axis xyz=\"{} {} {}\"/>\n"
        "    <limit lower=\"{}\" upper=\"{}\" velocity=\"{}\" effort=\"0\"/>\n  </joint>\n",
        escapeXml(joint.name), chain.type == JointType::Prismatic ? "prismatic" : "revolute",
        linkName(i), linkName(i + 1), origin(chain.origin), number(chain.axis.x()),
        number(chain.axis.y()), number(chain.axis.z()), number(limits.min), number(limits.max),
        number(limits.max_velocity));
  }
  out += fmt::format(
      "  <joint name=\"flange\" type=\"fixed\">\n    <parent link=\"link_6\"/>\n    <child "
      "link=\"flange\"/>\n    {}\n  </joint>\n",
      origin(model.flangeInLastJoint()));
  out += fmt::format(
      "  <joint name=\"tcp\" type=\"fixed\">\n    <parent link=\"flange\"/>\n    <child "
      "link=\"tcp\"/>\n    {}\n  </joint>\n</robot>\n",
      origin(model.toolFrame()));
  return out;
}

std::string robotLimitsYaml(const RobotModel& model) {
  std::string out = fmt::format(
      "# Acceleration and jerk limits of robot {} (pickplace robot export), read with the URDF\n"
      "# beside it: rad/s^2 and rad/s^3 (m/s^2 and m/s^3 for prismatic joints).\n"
      "units: {{length: m, angle: rad}}\njoints:\n",
      model.name());
  for (int i = 0; i < kDof; ++i) {
    const JointSpec& joint = model.joint(i);
    out += fmt::format("  \"{}\": {{max_acceleration: {}, max_jerk: {}}}\n", joint.name,
                       number(joint.limits.max_acceleration), number(joint.limits.max_jerk));
  }
  return out;
}

}  // namespace pickplace
