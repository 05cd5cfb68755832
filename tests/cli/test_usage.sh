#!/usr/bin/env bash
# The command line itself: help and version (usage errors are rows of test_bad_input.sh's table).
source "$(dirname "$0")/lib.sh"

"$HEXEMBED" --help >"$WORK/help" 2>&1 && grep -q "mesh" "$WORK/help" && grep -q "check" "$WORK/help" && grep -q "info" "$WORK/help" \
  && pass || fail "--help does not list the subcommands"
"$HEXEMBED" mesh --help >"$WORK/help" 2>&1 && grep -q -- "--cell-size" "$WORK/help" && grep -q -- "--method" "$WORK/help" \
  && pass || fail "mesh --help does not list its options"
v=$("$HEXEMBED" --version 2>&1) && [[ "$v" =~ ^hexembed\ [0-9]+\.[0-9]+\.[0-9]+$ ]] && pass || fail "--version printed '$v'"

finish
