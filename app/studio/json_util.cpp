#include "studio/json_util.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <unordered_set>
#include <vector>

#include "pickplace/formats/document_limits.hpp"

#include "pickplace/core/rotation.hpp"

namespace pickplace::studio {

namespace {

/// nlohmann's SAX events built into a document, with the checks of parseRequestJson. (Its own
/// parser callback would do, but its DOM builder rescans the parent container at every closing
/// brace: quadratic in an array of objects.)
template <class J>
class CheckedDocument {
 public:
  using number_integer_t = typename J::number_integer_t;
  using number_unsigned_t = typename J::number_unsigned_t;
  using number_float_t = typename J::number_float_t;
  using string_t = typename J::string_t;
  using binary_t = typename J::binary_t;

  J root;
  std::optional<ApiError> error;

  bool null() { return value(J(nullptr)); }
  bool boolean(bool v) { return value(J(v)); }
  bool number_integer(number_integer_t v) { return value(J(v)); }
  bool number_unsigned(number_unsigned_t v) { return value(J(v)); }
  bool number_float(number_float_t v, const string_t&) { return value(J(v)); }
  bool string(string_t& v) { return value(J(std::move(v))); }
  bool binary(binary_t& v) { return value(J::binary(std::move(v))); }
  bool start_object(std::size_t) { return open(J::object()); }
  bool start_array(std::size_t) { return open(J::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool key(string_t& k) {
    Frame& frame = frames_.back();
    if (!frame.keys.insert(k).second) {
      return refuse(kBadRequest, fmt::format("{}: the key is given twice", path(&k)));
    }
    frame.key = k;
    return true;
  }
  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& e) {
    if (e.id == 406) {  // a number out of the range of a double
      const std::string what = e.what();
      const auto quote = what.find('\'');
      const std::string literal =
          quote == std::string::npos ? "the number" : what.substr(quote, 42);
      return refuse(kBadRequest, fmt::format("{}: {} is out of range (at byte {})", path(nullptr),
                                             literal, position));
    }
    return refuse(kBadRequest,
                  fmt::format("request body is not valid JSON (at byte {})", position));
  }

 private:
  struct Frame {
    J* value = nullptr;
    std::size_t index = 0;                 ///< arrays: the next element's index
    std::string key;                       ///< objects: the last key
    std::unordered_set<std::string> keys;  ///< objects: every key so far
  };
  std::vector<Frame> frames_;
  std::size_t nodes_ = 0;

  bool refuse(int status, std::string message) {
    error = ApiError{status, std::move(message), nlohmann::json::object()};
    return false;
  }

  /// Where the parser is ("tasks[0].place.xyz[2]"); `key` is a key being added.
  std::string path(const string_t* key) const {
    std::string out;
    for (const Frame& frame : frames_) {
      const bool innermost = &frame == &frames_.back();
      if (frame.value->is_array()) {
        // place() has counted an open element already; the innermost one is still coming.
        out += fmt::format("[{}]", innermost ? frame.index : frame.index - 1);
      } else if (!innermost || key == nullptr) {
        out += (out.empty() ? "" : ".") + frame.key;
      }
    }
    if (key != nullptr) out += (out.empty() ? "" : ".") + *key;
    return out.empty() ? "request body" : out;
  }

  /// The place for the next value: the root, an array's end or the object's last key.
  J* place(J&& v) {
    if (frames_.empty()) {
      root = std::move(v);
      return &root;
    }
    Frame& frame = frames_.back();
    if (frame.value->is_array()) {
      frame.value->push_back(std::move(v));
      ++frame.index;
      return &frame.value->back();
    }
    J& slot = (*frame.value)[frame.key];
    slot = std::move(v);
    return &slot;
  }

  bool count() {
    if (++nodes_ > kMaxDocumentNodes) {
      return refuse(kPayloadTooLarge, fmt::format("{}: more than {} values in the request body",
                                                  path(nullptr), kMaxDocumentNodes));
    }
    return true;
  }

  bool value(J&& v) {
    if (!count()) return false;
    place(std::move(v));
    return true;
  }

  bool open(J&& container) {
    if (!count()) return false;
    if (frames_.size() >= kMaxDocumentDepth) {
      return refuse(kPayloadTooLarge, fmt::format("{}: nested more than {} levels deep",
                                                  path(nullptr), kMaxDocumentDepth));
    }
    J* slot = place(std::move(container));
    frames_.push_back(Frame{slot, 0, {}, {}});
    return true;
  }

  bool close() {
    frames_.pop_back();
    return true;
  }
};

}  // namespace

template <class J>
ApiResult<J> parseRequestJson(std::string_view body) {
  CheckedDocument<J> document;
  try {
    const bool ok = J::sax_parse(body, &document);
    if (document.error) return tl::unexpected(*document.error);
    if (!ok) return apiFail(kBadRequest, "request body is not valid JSON");
  } catch (const std::exception& e) {
    return apiFail(kBadRequest, fmt::format("request body is not valid JSON: {}", e.what()));
  }
  return std::move(document.root);
}

template ApiResult<nlohmann::json> parseRequestJson<nlohmann::json>(std::string_view);
template ApiResult<nlohmann::ordered_json> parseRequestJson<nlohmann::ordered_json>(
    std::string_view);

ApiResult<nlohmann::json> parseJsonObject(const std::string& body) {
  if (body.find_first_not_of(" \t\r\n") == std::string::npos) return nlohmann::json::object();
  auto j = parseRequestJson<nlohmann::json>(body);
  if (!j) return j;
  if (!j->is_object()) return apiFail(kBadRequest, "request body must be a JSON object");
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
