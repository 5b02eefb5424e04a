#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang with ASan and UBSan, in build-fuzz) and runs each
# for SECONDS (default 60) from the committed seeds in fuzz/corpus/<target>. What it finds goes
# to build-fuzz/corpus/<target> (new inputs) and build-fuzz/artifacts/ (crashes, each to be
# made a regression test). `make fuzz` runs 60 s each, `make test` 5 s, `make test-deep` 300 s.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
build=${FUZZ_BUILD:-build-fuzz}
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
if [ ! -f "$build/build.ninja" ]; then
  CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DPICKPLACE_FUZZ=ON "${launcher[@]}" >/dev/null
fi
cmake --build "$build" -j "${JOBS:-$(nproc)}" --target fuzz_targets
mkdir -p "$build/artifacts"
failed=()
for target in fuzz_task_file fuzz_robot_file fuzz_urdf fuzz_studio_request fuzz_http_head fuzz_batch_line; do
  mkdir -p "$build/corpus/$target"
  echo "fuzz: $target for ${seconds} s"
  # allocator_may_return_null: a failed allocation throws bad_alloc, as it does outside ASan.
  if ! ASAN_OPTIONS=allocator_may_return_null=1:detect_leaks=1 \
    LSAN_OPTIONS=suppressions="$PWD/fuzz/lsan.supp":print_suppressions=0 \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$build/bin/$target" -max_total_time="$seconds" -timeout=30 -rss_limit_mb=2048 \
    -max_len=16384 -print_final_stats=1 -artifact_prefix="$build/artifacts/$target-" \
    "$build/corpus/$target" "fuzz/corpus/$target" >"$build/$target.log" 2>&1; then
    tail -40 "$build/$target.log"
    failed+=("$target")
  else
    grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$build/$target.log" | tr '\n' ' '
    echo
  fi
done
if ((${#failed[@]})); then
  echo "fuzz: ${failed[*]} found a crash (input in $build/artifacts/): make it a regression test"
  exit 1
fi
echo "fuzz: no crash"
