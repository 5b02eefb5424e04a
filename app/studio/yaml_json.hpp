#pragma once
// The studio's YAML <-> JSON conversion lives in formats (it reads with the same limits and
// duplicate-key check as the task and robot readers).
#include "pickplace/formats/yaml_json.hpp"
