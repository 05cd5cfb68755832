#!/usr/bin/env bash
# Fuzzing campaigns with libFuzzer. Builds ./build-fuzz with clang-14 (the whole library instrumented
# for coverage, AddressSanitizer and UndefinedBehaviorSanitizer), then runs each fuzz target for a
# fixed number of executions, one after the other (niced), starting from its seeds
# (tests/fuzz/seeds/<target>) and the corpus it grew before (build-fuzz/corpus/<target>).
#
# Usage: bash scripts/fuzz.sh [RUNS] [TARGET...]
#   RUNS    executions per target (default 1000000)
#   TARGET  stl obj off ply msh step_text (the default set), or step (the whole OpenCASCADE import:
#           a few milliseconds per input, so only when named)
# Prints one line per target: executions, crashes, seconds. A crashing input is kept as
# build-fuzz/crashes/<target>/crash-*; fix the bug, then add the input to tests/fuzz/seeds/<target>/
# so that the replay tier (ctest -L fuzz) keeps it. Exits 1 when a target crashed.
set -uo pipefail
cd "$(dirname "$0")/.."
runs="${1:-1000000}"
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(stl obj off ply msh step_text)
bash scripts/install-deps.sh || exit 1
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=Fuzz -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_CXX_FLAGS_FUZZ="-O1 -gline-tables-only" -DHEXEMBED_SANITIZE=fuzzer-no-link,address,undefined \
  -DHEXEMBED_BUILD_FUZZ=ON -DHEXEMBED_BUILD_BENCH=OFF -DHEXEMBED_BUILD_CORPUS=OFF >/dev/null || exit 1
cmake --build build-fuzz -j "$jobs" --target "${targets[@]/#/fuzz_}" || exit 1

export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$PWD/scripts/ubsan.supp"
crashed=0
printf '%-10s %12s %8s %8s\n' target executions crashes seconds
for t in "${targets[@]}"; do
  corpus="build-fuzz/corpus/$t" crashes="build-fuzz/crashes/$t" log="build-fuzz/fuzz_$t.log"
  mkdir -p "$corpus" "$crashes"
  stamp=$(mktemp)
  start=$(date +%s)
  nice -n 10 "build-fuzz/tests/fuzz_$t" -runs="$runs" -max_len=16384 -timeout=20 -rss_limit_mb=2560 \
    -print_final_stats=1 -artifact_prefix="$crashes/" "$corpus" "tests/fuzz/seeds/$t" >"$log" 2>&1
  rc=$?
  execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | tail -n 1 | grep -o '[0-9]*$')
  found=$(find "$crashes" -type f -newer "$stamp" 2>/dev/null | wc -l)
  rm -f "$stamp"
  [ $rc -ne 0 ] && [ "$found" -eq 0 ] && found=1  # a crash libFuzzer could not save
  printf '%-10s %12s %8s %8s\n' "$t" "${execs:-?}" "$found" "$(($(date +%s) - start))"
  if [ $rc -ne 0 ]; then
    crashed=1
    grep -m 3 -E 'ERROR|runtime error|SUMMARY' "$log" | sed 's/^/    /'
  fi
done
exit $crashed
