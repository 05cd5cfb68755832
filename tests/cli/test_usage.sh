#!/usr/bin/env bash
# The command line itself: help, version, usage errors (exit 2, one line).
source "$(dirname "$0")/lib.sh"

"$HEXEMBED" --help >"$WORK/help" 2>&1 && grep -q "mesh" "$WORK/help" && grep -q "check" "$WORK/help" && grep -q "info" "$WORK/help" \
  && pass || fail "--help does not list the subcommands"
"$HEXEMBED" mesh --help >"$WORK/help" 2>&1 && grep -q -- "--cell-size" "$WORK/help" && grep -q -- "--method" "$WORK/help" \
  && pass || fail "mesh --help does not list its options"
v=$("$HEXEMBED" --version 2>&1) && [[ "$v" =~ ^hexembed\ [0-9]+\.[0-9]+\.[0-9]+$ ]] && pass || fail "--version printed '$v'"

printf 'solid x\nendsolid x\n' >"$WORK/m.stl"
expect_error "no subcommand" ""
expect_error "unknown option" "--bogus" mesh "$WORK/m.stl" -o "$WORK/out/x.msh" --bogus
expect_error "both sizes" "" mesh "$WORK/m.stl" -o "$WORK/out/x.msh" --cells 10 --cell-size 0.1
expect_error "bad method" "" mesh "$WORK/m.stl" -o "$WORK/out/x.msh" --method nonsense
expect_error "negative size" "" mesh "$WORK/m.stl" -o "$WORK/out/x.msh" --cell-size -1
expect_error "unknown output format" "x.docx" mesh "$WORK/m.stl" -o "$WORK/out/x.docx" --cells 10
expect_error "placement out of range" "" mesh "$WORK/m.stl" -o "$WORK/out/x.msh" --cells 10 --placement 4
expect_error "missing output folder" "nowhere" mesh "$WORK/m.stl" -o "$WORK/out/nowhere/x.msh" --cells 10
finish
