#!/usr/bin/env bash
# The module-layer check (cmake/check_layers.cmake) passes on the tree as it is and stops on an
# include that goes up (core -> program) or sideways (motion -> collision), naming file and line.
# usage: layers_test.sh CMAKE SOURCE_DIR LAYERS
set -euo pipefail
cmake_bin=$1 root=$2 layers=$3
check() { "$cmake_bin" -DROOT="$1" "-DLAYERS=$layers" -P "$root/cmake/check_layers.cmake" 2>&1; }

check "$root" >/dev/null || { echo "FAIL: the layer check refuses the tree as it is"; check "$root"; exit 1; }
echo "ok: the tree as it is passes"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
expect_refused() {  # module file include
  rm -rf "$work/tree" && mkdir -p "$work/tree" && cp -r "$root/include" "$root/src" "$work/tree/"
  printf '#include "%s"\n' "$3" >"$work/tree/src/$1/$2"
  if out=$(check "$work/tree"); then
    echo "FAIL: src/$1/$2 including $3 passed the layer check"; exit 1
  fi
  grep -q "src/$1/$2:1" <<<"$out" || { echo "FAIL: the refusal does not name src/$1/$2:1:"; echo "$out"; exit 1; }
  echo "ok: src/$1/$2 including $3 is refused at its line"
}
expect_refused core upward.cpp pickplace/program/task.hpp
expect_refused motion sideways.cpp pickplace/collision/cell.hpp
expect_refused kinematics private_up.cpp program/plan_checks.hpp
