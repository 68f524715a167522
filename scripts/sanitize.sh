#!/usr/bin/env bash
# Sanitizers and fuzzing (issue 18 item 7), `make sanitize`; meant for .ci/run once its cost is
# measured (docs/notes/2026-12-22-sanitizers.md):
#  1. an ASan+UBSan tree (clang, -O1) with the libFuzzer harnesses: the framework's and the cores'
#     unit tests (ctest label `sanitize`, listed in cmake/SanitizerTests.cmake) and the inputs of
#     past fuzz findings (tests/fuzz/regressions);
#  2. each harness run for FUZZ_SECONDS from a copy of its corpus (tests/fuzz/corpus/<harness>);
#     a crash, leak, timeout or finding fails the script and leaves the input in build-asan/fuzz/;
#  3. a TSan tree: the realtime scheduler, replay and depth_lsd's mapping thread (label `tsan`).
# Each step prints its wall time. Usage: scripts/sanitize.sh [asan|fuzz|tsan ...] (default: all).
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-2}
FUZZ_SECONDS=${FUZZ_SECONDS:-30}
steps=("$@")
[ ${#steps[@]} -eq 0 ] && steps=(asan fuzz tsan)
# -O1 with line tables: ASan's usual optimisation level, symbolised reports, a third of -O2 -g's
# object size.
common=(-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo
        "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only -DNDEBUG"
        -DTRAILSCOPE_BUILD_BENCHMARKS=OFF -DTRAILSCOPE_WITH_ROS=OFF)
timed() {
  local name=$1 start=$SECONDS
  shift
  "$@"
  echo "sanitize: $name took $((SECONDS - start)) s"
}
run_fuzzers() {
  local failed=0
  for h in graph_loader camera_reader eval_file sequence_reader; do
    local work
    work=$(mktemp -d)
    cp tests/fuzz/corpus/"$h"/* "$work"/
    # -timeout: one input taking longer is a hang; -rss_limit_mb: one needing more is a finding.
    if ! build-asan/fuzz/fuzz_"$h" "$work" -max_total_time="$FUZZ_SECONDS" -timeout=10 \
        -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=build-asan/fuzz/"$h"- \
        >build-asan/fuzz/"$h".log 2>&1; then
      echo "sanitize: fuzz_$h found a problem (input in build-asan/fuzz/$h-*):"
      tail -40 build-asan/fuzz/"$h".log
      failed=1
    else
      echo "sanitize: fuzz_$h: $(grep -E 'stat::number_of_executed_units' build-asan/fuzz/"$h".log | awk '{print $2}') inputs, no finding"
    fi
    rm -rf "$work"
  done
  return $failed
}
for step in "${steps[@]}"; do
  case $step in
    asan)
      timed "asan configure" cmake -S . -B build-asan "${common[@]}" -DTRAILSCOPE_SANITIZE=address \
        -DTRAILSCOPE_FUZZ=ON >/dev/null
      timed "asan build" cmake --build build-asan -j"$JOBS" --target sanitize_tests fuzzers
      timed "asan tests" ctest --test-dir build-asan -L sanitize -j"$JOBS" --output-on-failure ;;
    fuzz)
      timed "fuzzing" run_fuzzers ;;
    tsan)
      timed "tsan configure" cmake -S . -B build-tsan "${common[@]}" -DTRAILSCOPE_SANITIZE=thread \
        >/dev/null
      timed "tsan build" cmake --build build-tsan -j"$JOBS" --target tsan_tests
      timed "tsan tests" ctest --test-dir build-tsan -L tsan -j"$JOBS" --output-on-failure ;;
    *) echo "usage: scripts/sanitize.sh [asan|fuzz|tsan ...]" >&2; exit 2 ;;
  esac
done
