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
# The time budget (the whole CI under ~20 minutes on 2 cores): the full tier took 2029 test-seconds
# under the sanitizers (1166 s on 2 loaded cores). Left out are the tests of 10 s or more whose code
# other, smaller tests run too: cli.test_mesh (295 s: the normal tier's end-to-end run of the
# bracket in four formats), the final mesh of pyramid4 and cshape (342 s, 14 s), the two meshes left
# inverted twice (214 s, 149 s), three smoothing sweeps tests and the guarded relaxation (85 s), the
# comparison with hexcheck (27 s). Kept: every other unit test, the other cli tests (bad input, hardening,
# interruption, usage) and every fuzz replay. HEXEMBED_SANITIZE_ALL=1 runs all of them.
exclude='^(cli\.test_mesh|Generated/CompleteModel\.FinalMeshIsEquivalentOnTheGeometryAndValid/"(pyramid4|cshape)"|Complete\.HexesLeftInvertedGetASecondAttemptWithTheGuardedRelaxation|MeshModel\.HexesLeftInvertedAreReportedRegionByRegion|Smooth\.(NoHexEdgeShrinksBelowItsFloor|CurveNodesKeepTheirOrderAndPartOfTheirGap|SameNodesWithOneThread)|Project\.GuardedRelaxationKeepsEveryHexWithinItsAllowance|AgreesWithHexcheck\.SameVerdictAndFigures)$'
[ -n "${HEXEMBED_SANITIZE_ALL:-}" ] && exclude='^$'
ctest --test-dir build-sanitize --output-on-failure -j "$jobs" --timeout 900 -L 'unit|cli|fuzz' -E "$exclude" "$@"
echo "sanitizers: build $((built - start)) s, tests $(($(date +%s) - built)) s"
