#pragma once
// The error type: a full sentence for people, plus where it happened when known.
#include <string>
#include <tl/expected.hpp>

namespace pickplace {

struct Error {
  std::string message;  ///< e.g. "seed6r.yaml:12:7: joints[2].limits.min: not a number"
};

template <class T>
using Result = tl::expected<T, Error>;

inline tl::unexpected<Error> fail(std::string message) {
  return tl::unexpected<Error>(Error{std::move(message)});
}

}  // namespace pickplace
