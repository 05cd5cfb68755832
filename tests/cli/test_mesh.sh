#!/usr/bin/env bash
# The main job as a user runs it: mesh the bundled L-bracket (final stage, four formats), check it, and the properties a user relies
# on: byte-identical output for any thread count, ASCII and binary MSH agree, the JSON report, and a
# meshing failure exits 1 with per-entity (a slot below the cell) or per-region (inverted hexes) diagnostics and writes nothing.
source "$(dirname "$0")/lib.sh"
MODEL="$SRC/examples/lbracket.step"
[ -f "$MODEL" ] || { echo "missing $MODEL"; exit 1; }
mkdir -p "$WORK/o"

"$HEXEMBED" mesh "$MODEL" -o "$WORK/o/a.msh" -o "$WORK/o/a.vtu" -o "$WORK/o/a.exo" -o "$WORK/o/a.inp" --report "$WORK/o/r.json" \
  --threads 1 -q 2>"$WORK/err"
rc=$?
[ $rc -eq 0 ] && pass || fail "mesh exited $rc: $(cat "$WORK/err")"
[ -s "$WORK/o/a.msh" ] && [ -s "$WORK/o/a.vtu" ] && [ -s "$WORK/o/a.exo" ] && [ -s "$WORK/o/a.inp" ] && pass || fail "outputs missing"
grep -q '"quality"' "$WORK/o/r.json" && grep -q '"sj_histogram"' "$WORK/o/r.json" && grep -q '"completion"' "$WORK/o/r.json" \
  && pass || fail "report lacks the quality and completion figures"
[ ! -s "$WORK/err" ] && pass || fail "--quiet still printed: $(cat "$WORK/err")"
grep -q '"stages"' "$WORK/o/r.json" && grep -q '"peak_memory_bytes"' "$WORK/o/r.json" && grep -q '"hexes"' "$WORK/o/r.json" \
  && pass || fail "report lacks stages/peak memory/counts"
"$HEXEMBED" mesh "$MODEL" -o "$WORK/o/b.msh" --threads 2 -q && cmp -s "$WORK/o/a.msh" "$WORK/o/b.msh" \
  && pass || fail "output differs between 1 and 2 threads"
"$HEXEMBED" mesh "$MODEL" -o "$WORK/o/c.msh" --binary -q && pass || fail "binary mesh failed"
"$HEXEMBED" check "$WORK/o/a.msh" --cad "$MODEL" >"$WORK/check" && grep -q '^PASS' "$WORK/check" \
  && pass || fail "hexembed check rejects the mesh: $(tail -n 3 "$WORK/check")"
"$HEXEMBED" check "$WORK/o/c.msh" >"$WORK/checkb" && grep -q '^PASS' "$WORK/checkb" \
  && pass || fail "hexembed check rejects the binary mesh: $(tail -n 3 "$WORK/checkb")"
if [ -n "$SHARED" ] && [ -f "$SHARED/tools/hexcheck.py" ] && /usr/bin/python3 -c 'import gmsh, numpy, scipy' 2>/dev/null; then
  /usr/bin/python3 "$SHARED/tools/hexcheck.py" "$WORK/o/a.msh" --cad "$MODEL" --min-sj 0.2 --max-dist-cells 0.05 >"$WORK/hc" 2>&1 \
    && pass || fail "hexcheck.py rejects the mesh: $(tail -n 3 "$WORK/hc")"
else
  echo "skip: hexcheck.py or python3-gmsh absent"
fi

# Cells larger than the C-shape's 0.6 gap: the entity is named with a size that captures it (half the gap).
"$HEXEMBED" mesh "$SRC/examples/cshape.step" --cells 10 --stage base -o "$WORK/cs.msh" --report "$WORK/cs.json" 2>"$WORK/errcs"
grep -q "warning: .* features smaller than the cell (1).*narrow gap, 0.6: --cell-size 0.3" "$WORK/errcs" \
  && pass || fail "no per-entity warning for the gap: $(cat "$WORK/errcs")"
/usr/bin/python3 -c 'import json,sys; f=json.load(open(sys.argv[1]))["features_below_cell"]; sys.exit(0 if f and all(x["size"] < 1 and abs(x["suggested_cell_size"] - x["size"] / 2) < 1e-12 for x in f) else 1)' "$WORK/cs.json" \
  && pass || fail "report lacks features_below_cell: $(cat "$WORK/cs.json" | head -c 400)"

# One grid placement on request: the bundled two boxes at 20 cells through the vertices (y = 0.5 half way between
# planes, where the interface's curves must follow the junction of the three regions) embed as they are.
"$HEXEMBED" mesh "$SRC/examples/two_boxes.step" --cells 20 --stage base --placement 0 -o "$WORK/tb.msh" 2>"$WORK/errtb" \
  && ! grep -q "trying the grid" "$WORK/errtb" && "$HEXEMBED" check "$WORK/tb.msh" | grep -q '^PASS' \
  && pass || fail "two_boxes on placement 0: $(cat "$WORK/errtb")"

# Hexes that stay inverted are reported region by region: the pyramid without boundary sheets keeps inverted
# hexes around its apex (vertex 4, valence 4); the line names the volume and the vertex, the report's regions add
# up to the count, and no mesh is written.
"$HEXEMBED" mesh "$SRC/examples/pyramid4.step" --cells 10 --pillow none -o "$WORK/pn.msh" --report "$WORK/pn.json" 2>"$WORK/errpn"
rc=$?
[ $rc -eq 1 ] && pass || fail "pyramid4 without sheets exited $rc, expected 1: $(cat "$WORK/errpn")"
grep -q "volume 0: [0-9]* inverted hexes around (.*), at vertex 4 (worst scaled Jacobian" "$WORK/errpn" \
  && pass || fail "no per-region line for the apex: $(cat "$WORK/errpn")"
/usr/bin/python3 -c 'import json,sys; r=json.load(open(sys.argv[1])); g=r["inverted_regions"]; sys.exit(0 if g and sum(x["hexes"] for x in g) == r["quality"]["inverted"] else 1)' "$WORK/pn.json" \
  && pass || fail "report's inverted_regions do not add up: $(head -c 400 "$WORK/pn.json")"
[ ! -e "$WORK/pn.msh" ] && pass || fail "a failed mesh was written"
# The second completion attempt (guarded relaxation) ran, is said, and the report has both attempts' worst values.
grep -q "after a second attempt with the guarded relaxation; the first ended at" "$WORK/errpn" \
  && pass || fail "the failure does not say that a second attempt was made: $(cat "$WORK/errpn")"
/usr/bin/python3 -c 'import json,sys; c=json.load(open(sys.argv[1]))["completion"]; sys.exit(0 if "first_attempt_min_scaled_jacobian" in c and isinstance(c["guarded_relaxation"], bool) else 1)' "$WORK/pn.json" \
  && pass || fail "the report lacks the first attempt: $(head -c 400 "$WORK/pn.json")"

# A vertex of valence 7 gets a pillowed node (valence enrichment): exit 0, the note says so.
PYR7="$SHARED/models/paper/pyramid7.step"
if [ -f "$PYR7" ]; then
  mkdir -p "$WORK/o7"
  "$HEXEMBED" mesh "$PYR7" --cells 20 --stage base -o "$WORK/o7/p7.msh" 2>"$WORK/err7"
  rc=$?
  [ $rc -eq 0 ] && pass || fail "pyramid7 exited $rc, expected 0: $(cat "$WORK/err7")"
  grep -q "pillowed for their valence" "$WORK/err7" && pass || fail "no pillow note: $(cat "$WORK/err7")"
  [ -s "$WORK/o7/p7.msh" ] && pass || fail "no mesh written"
else
  echo "skip: ../shared/models/paper/pyramid7.step absent"
fi

# A slot thinner than the cell cannot be embedded: exit 1, the diagnostics name the entities, no mesh written.
CSHAPE="$SHARED/models/paper/cshape.step"
if [ -f "$CSHAPE" ]; then
  "$HEXEMBED" mesh "$CSHAPE" --cells 6 -o "$WORK/o/cs.msh" 2>"$WORK/errcs"
  rc=$?
  [ $rc -eq 1 ] && pass || fail "cshape at 6 cells exited $rc, expected 1"
  grep -q -E "(surface|curve|vertex|volume) [0-9]*: " "$WORK/errcs" && pass || fail "no entity diagnostic: $(cat "$WORK/errcs")"
  [ ! -e "$WORK/o/cs.msh" ] && pass || fail "a failed mesh was written"
  [ -z "$(ls -A "$WORK/o" | grep -v -E '^(a|b|c)\.(msh|vtu|exo|inp)$|^r\.json$')" ] && pass || fail "stray files: $(ls -A "$WORK/o")"
else
  echo "skip: ../shared/models/paper/cshape.step absent"
fi
finish
