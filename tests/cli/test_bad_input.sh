#!/usr/bin/env bash
# Bad input: one clear error line naming the file, exit 2, no output left behind.
source "$(dirname "$0")/lib.sh"
OUT="$WORK/out/m.msh"

# A closed cube as ASCII STL (12 triangles, outward), and variants of it.
cube_tris() {
  cat <<'T'
0 0 0  0 1 0  1 1 0
0 0 0  1 1 0  1 0 0
0 0 1  1 0 1  1 1 1
0 0 1  1 1 1  0 1 1
0 0 0  1 0 0  1 0 1
0 0 0  1 0 1  0 0 1
0 1 0  0 1 1  1 1 1
0 1 0  1 1 1  1 1 0
0 0 0  0 0 1  0 1 1
0 0 0  0 1 1  0 1 0
1 0 0  1 1 0  1 1 1
1 0 0  1 1 1  1 0 1
T
}
write_stl() {  # reads "ax ay az bx by bz cx cy cz" lines on stdin
  echo "solid t"
  while read -r ax ay az bx by bz cx cy cz; do
    [ -z "$ax" ] && continue
    printf 'facet normal 0 0 0\nouter loop\nvertex %s %s %s\nvertex %s %s %s\nvertex %s %s %s\nendloop\nendfacet\n' \
      "$ax" "$ay" "$az" "$bx" "$by" "$bz" "$cx" "$cy" "$cz"
  done
  echo "endsolid t"
}

: >"$WORK/empty.step"
expect_error "empty file" "empty.step" mesh "$WORK/empty.step" -o "$OUT" --cells 10
expect_error "missing file" "nothere.step" mesh "$WORK/nothere.step" -o "$OUT" --cells 10
echo "not a model" >"$WORK/model.xyz"
expect_error "unknown extension" "model.xyz" mesh "$WORK/model.xyz" -o "$OUT" --cells 10
awk 'BEGIN { srand(7); for (i = 0; i < 3000; i++) printf "%c", int(rand() * 94) + 32 }' >"$WORK/garbled.step"
expect_error "garbled STEP" "garbled.step" mesh "$WORK/garbled.step" -o "$OUT" --cells 10
if [ -f "$SRC/examples/lbracket.step" ]; then
  n=$(wc -c <"$SRC/examples/lbracket.step")
  head -c $((n * 6 / 10)) "$SRC/examples/lbracket.step" >"$WORK/truncated.step"
  expect_error "truncated STEP" "truncated.step" mesh "$WORK/truncated.step" -o "$OUT" --cells 10
else
  fail "examples/lbracket.step is missing"
fi
cube_tris | head -n 11 | write_stl >"$WORK/open.stl"
expect_error "open mesh" "open.stl" mesh "$WORK/open.stl" -o "$OUT" --cells 10
{ cube_tris; cube_tris | awk '{ for (i = 1; i <= NF; i += 3) { $i = $i + 1; $(i+1) = $(i+1) + 1 } print }'; } | write_stl >"$WORK/nonmanifold.stl"
expect_error "non-manifold mesh (two cubes sharing an edge)" "nonmanifold.stl" mesh "$WORK/nonmanifold.stl" -o "$OUT" --cells 10
cube_tris | sed '3s/^0 0 1/nan 0 1/' | write_stl >"$WORK/nan.stl"
expect_error "NaN coordinate" "nan.stl" mesh "$WORK/nan.stl" -o "$OUT" --cells 10
cube_tris | awk '{ $3 = 0; $6 = 0; $9 = 0; print }' | write_stl >"$WORK/flat.stl"
expect_error "zero-volume model" "flat.stl" mesh "$WORK/flat.stl" -o "$OUT" --cells 10
cube_tris | write_stl >"$WORK/cube.stl"
expect_error "absurd resolution" "cells" mesh "$WORK/cube.stl" -o "$OUT" --cell-size 1e-9
# Too little memory: cap the address space, ask for a grid that needs more (checked before allocating).
( ulimit -v 3000000; expect_error "too little memory" "memory" mesh "$WORK/cube.stl" -o "$OUT" --cells 1000; exit $failures )
[ $? -eq 0 ] && pass || fail "too little memory"
expect_error "check: unreadable mesh" "garbled.step" check "$WORK/garbled.step"
finish
