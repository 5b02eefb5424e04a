#include "studio/json_util.hpp"

#include <fmt/format.h>

#include <cmath>

#include "pickplace/core/rotation.hpp"

namespace pickplace::studio {

ApiResult<nlohmann::json> parseJsonObject(const std::string& body) {
  if (body.find_first_not_of(" \t\r\n") == std::string::npos) return nlohmann::json::object();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(body);
  } catch (const nlohmann::json::parse_error& e) {
    return apiFail(kBadRequest, fmt::format("request body is not valid JSON (at byte {})", e.byte));
  }
  if (!j.is_object()) return apiFail(kBadRequest, "request body must be a JSON object");
  return j;
}

ApiResult<double> readNumber(const nlohmann::json& j, const std::string& what) {
  if (!j.is_number()) return apiFail(kBadRequest, fmt::format("{}: expected a number", what));
  const double value = j.get<double>();
  if (!std::isfinite(value)) {
    return apiFail(kBadRequest, fmt::format("{}: the value is not finite", what));
  }
  return value;
}

ApiResult<std::vector<double>> readNumbers(const nlohmann::json& j, std::size_t n,
                                           const std::string& what) {
  if (!j.is_array()) {
    return apiFail(kBadRequest, fmt::format("{}: expected an array of {} numbers", what, n));
  }
  if (j.size() != n) {
    return apiFail(kBadRequest, fmt::format("{}: expected {} numbers, got {}", what, n, j.size()));
  }
  std::vector<double> values;
  values.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    auto value = readNumber(j[i], fmt::format("{}[{}]", what, i));
    if (!value) return tl::unexpected(value.error());
    values.push_back(*value);
  }
  return values;
}

ApiResult<JointVector> readJointVector(const nlohmann::json& j, const std::string& what) {
  auto values = readNumbers(j, kDof, what);
  if (!values) return tl::unexpected(values.error());
  JointVector q;
  for (int i = 0; i < kDof; ++i) q[i] = (*values)[static_cast<std::size_t>(i)];
  return q;
}

ApiResult<Pose> readPose(const nlohmann::json& j, const std::string& what) {
  if (!j.is_object()) {
    return apiFail(kBadRequest,
                   fmt::format("{}: expected an object with \"matrix\" or \"position\"", what));
  }
  Pose X = Pose::Identity();
  if (j.contains("matrix")) {
    const nlohmann::json& m = j["matrix"];
    if (!m.is_array() || (m.size() != 4 && m.size() != 3)) {
      return apiFail(kBadRequest, fmt::format("{}.matrix: expected 4 rows of 4 numbers", what));
    }
    for (std::size_t r = 0; r < m.size(); ++r) {
      auto row = readNumbers(m[r], 4, fmt::format("{}.matrix[{}]", what, r));
      if (!row) return tl::unexpected(row.error());
      for (std::size_t c = 0; c < 4; ++c) {
        X.matrix()(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = (*row)[c];
      }
    }
    if (m.size() == 4) {
      const auto& M = X.matrix();
      if (std::abs(M(3, 0)) > 1e-9 || std::abs(M(3, 1)) > 1e-9 || std::abs(M(3, 2)) > 1e-9 ||
          std::abs(M(3, 3) - 1.0) > 1e-9) {
        return apiFail(kBadRequest, fmt::format("{}.matrix: the last row must be 0 0 0 1", what));
      }
    }
    if (!isRotation(X.linear(), 1e-6)) {
      return apiFail(kBadRequest, fmt::format("{}.matrix: the rotation is not orthonormal", what));
    }
    return X;
  }
  if (!j.contains("position")) {
    return apiFail(kBadRequest, fmt::format("{}: needs \"matrix\" or \"position\"", what));
  }
  auto p = readNumbers(j["position"], 3, what + ".position");
  if (!p) return tl::unexpected(p.error());
  X.translation() = Vector3((*p)[0], (*p)[1], (*p)[2]);
  if (j.contains("quaternion")) {
    auto q = readNumbers(j["quaternion"], 4, what + ".quaternion");
    if (!q) return tl::unexpected(q.error());
    Quaternion quat((*q)[0], (*q)[1], (*q)[2], (*q)[3]);
    if (quat.norm() < 1e-9) {
      return apiFail(kBadRequest, fmt::format("{}.quaternion: zero quaternion", what));
    }
    X.linear() = rotationFromQuaternion(quat.normalized());
  } else if (j.contains("rpy")) {
    auto rpy = readNumbers(j["rpy"], 3, what + ".rpy");
    if (!rpy) return tl::unexpected(rpy.error());
    X.linear() = rotationFromRpy(Rpy{(*rpy)[0], (*rpy)[1], (*rpy)[2]});
  }
  return X;
}

}  // namespace pickplace::studio
