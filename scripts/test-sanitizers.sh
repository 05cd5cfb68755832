#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer: builds the library, the CLI, the unit tests and the
# fuzz-target replays with clang-14 at -O1 in ./build-sanitize (no benchmarks, no corpus tier), then
# runs the unit, cli and fuzz (replay) tiers under both sanitizers. Any finding aborts its test.
# Extra arguments go to ctest (e.g. -R cad). Called by .ci/run after scripts/test.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc 2>/dev/null || echo 2)
start=$(date +%s)
cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=Sanitize \
  -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_CXX_FLAGS_SANITIZE="-O1 -gline-tables-only" -DCMAKE_EXE_LINKER_FLAGS_SANITIZE="" \
  -DHEXEMBED_SANITIZE=address,undefined -DHEXEMBED_BUILD_BENCH=OFF -DHEXEMBED_BUILD_CORPUS=OFF >/dev/null
cmake --build build-sanitize -j "$jobs"
built=$(date +%s)
# Leaks are reported too. Suppressions cover third-party code only (scripts/lsan.supp, ubsan.supp).
export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$PWD/scripts/ubsan.supp"
# The time budget (the whole CI under ~20 minutes on 2 cores): left out are the two unit tests that
# take minutes under the sanitizers (214 s and 149 s of the tier's ~600 s on 2 cores: both smooth a
# mesh left inverted twice, through code the other completion tests run too). Set
# HEXEMBED_SANITIZE_ALL=1 to run them as well.
exclude='^(Complete\.HexesLeftInvertedGetASecondAttemptWithTheGuardedRelaxation|MeshModel\.HexesLeftInvertedAreReportedRegionByRegion)$'
[ -n "${HEXEMBED_SANITIZE_ALL:-}" ] && exclude='^$'
ctest --test-dir build-sanitize --output-on-failure -j "$jobs" --timeout 900 -L 'unit|cli|fuzz' -E "$exclude" "$@"
echo "sanitizers: build $((built - start)) s, tests $(($(date +%s) - built)) s"
