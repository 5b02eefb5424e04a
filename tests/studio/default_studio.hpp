#pragma once
// The studio the route tests ask: the default configuration (built-in robots, the default
// program), made once per test binary.
#include "studio/studio.hpp"

namespace pickplace::studio::test {

inline const Studio& defaultStudio() {
  static const Studio instance = *Studio::create(StudioConfig{});
  return instance;
}

}  // namespace pickplace::studio::test
