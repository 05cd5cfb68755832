#!/usr/bin/env bash
# Builds hexembed and runs the whole test suite (unit, corpus, command line, fuzz replay).
# The corpus tier uses ../shared/models when present and skips with a message otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
jobs=$(nproc 2>/dev/null || echo 2)
ctest --test-dir build --output-on-failure -j "$jobs" --timeout 600
