#pragma once
// JSON helpers of the studio's API: reading typed values out of request bodies with messages
// that name the field, and writing poses and joint vectors.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <string_view>

#include "pickplace/formats/json.hpp"

#include "pickplace/core/error.hpp"
#include "pickplace/core/types.hpp"

namespace pickplace::studio {

/// Status codes used by the API.
inline constexpr int kOk = 200;
inline constexpr int kBadRequest = 400;
inline constexpr int kNotFound = 404;
inline constexpr int kMethodNotAllowed = 405;
inline constexpr int kPayloadTooLarge = 413;
inline constexpr int kUnsupportedMediaType = 415;
inline constexpr int kUnprocessable = 422;  ///< well-formed, but cannot be planned/solved
inline constexpr int kInternalError = 500;

/// An error with the HTTP status it maps to.
struct ApiError {
  int status = kBadRequest;
  std::string message;
  /// More fields of the error answer (e.g. the stage a plan failed at); an object.
  nlohmann::json details = nlohmann::json::object();
  /// The library error's kind; none for the server's own errors (then "bad_input" for a 4xx,
  /// null for a 500).
  std::optional<ErrorKind> kind = std::nullopt;
  ErrorLocation location = {};
};

template <class T>
using ApiResult = tl::expected<T, ApiError>;

inline tl::unexpected<ApiError> apiFail(int status, std::string message) {
  return tl::unexpected<ApiError>(ApiError{status, std::move(message), nlohmann::json::object()});
}
/// A library error answered with `status`: its sentence, kind and location.
inline ApiError apiError(int status, const Error& error) {
  return ApiError{status, error.message, nlohmann::json::object(), error.kind, error.location};
}
inline tl::unexpected<ApiError> apiFail(int status, const Error& error) {
  return tl::unexpected<ApiError>(apiError(status, error));
}
/// The answer's "kind": the library error's, else "bad_input" for a 4xx and null for a 500.
inline nlohmann::json errorKindJson(const ApiError& error) {
  if (error.kind) return std::string(errorKindName(*error.kind));
  if (error.status >= kInternalError) return nullptr;
  return std::string(errorKindName(ErrorKind::BadInput));
}

/// Parses a request body as JSON, refusing what a reader must never see: a key twice in one
/// object (400), a number out of the range of a double (400, naming the field), and documents
/// past document_limits.hpp (413: depth, number of values). Never throws.
/// J is nlohmann::json or nlohmann::ordered_json.
template <class J>
ApiResult<J> parseRequestJson(std::string_view body);

/// Parses a request body as a JSON object (parseRequestJson); an empty body is an empty object.
ApiResult<nlohmann::json> parseJsonObject(const std::string& body);

/// A finite number at j[key] (or j itself when key is empty); `what` names it in messages.
ApiResult<double> readNumber(const nlohmann::json& j, const std::string& what);
/// An array of exactly n finite numbers.
ApiResult<std::vector<double>> readNumbers(const nlohmann::json& j, std::size_t n,
                                           const std::string& what);
ApiResult<JointVector> readJointVector(const nlohmann::json& j, const std::string& what);

/// A pose: {"matrix": 4x4 row-major} or {"position": [x,y,z], "rpy": [r,p,y]} or
/// {"position": [...], "quaternion": [w,x,y,z]}. Lengths in metres, angles in radians.
ApiResult<Pose> readPose(const nlohmann::json& j, const std::string& what);

/// {"matrix", "position", "rpy", "quaternion"} in m and rad.

}  // namespace pickplace::studio
