#pragma once
// Shared by the planner and simulator tests: task text to a task file and to a plan.
#include <stdexcept>
#include <string>

#include "pickplace/formats/task_file.hpp"
#include "pickplace/program/planner.hpp"

namespace pickplace::test {

/// The task file of YAML text; throws (failing the test) on a parse error.
inline TaskFile parse(const std::string& text) {
  auto file = parseTaskYaml(text, "t.yaml");
  if (!file) throw std::runtime_error(file.error().message);
  return std::move(file).value();
}

/// The plan of a task; throws (failing the test) when it does not plan.
inline Plan planOk(const TaskFile& task) {
  auto plan = planProgram(task);
  if (!plan) throw std::runtime_error(plan.error().message);
  return std::move(plan).value();
}

}  // namespace pickplace::test
