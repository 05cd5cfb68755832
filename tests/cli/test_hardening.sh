#!/usr/bin/env bash
# The in-between inputs as a user meets them: `hexembed info` reports a self-intersecting mesh
# (exit 0, the count, the first point and the shells there; JSON too) and a clean one; with
# --overlaps subtract it lists the resolved pair of an interfering assembly with its volume, and two
# boxes overlapping by a tenth of their size mesh and pass hexcheck against the subtracted assembly
# (written as STEP here); faces of a box exported apart by 1e-4 of its size (a STEP face model) sew
# and mesh, and the mesh checks against the box (the IGES case is tests/unit/cad/test_sewing.cpp:
# gmsh writes no IGES).
# The failing cases (exit 2, one line) are rows of test_bad_input.sh's table.
source "$(dirname "$0")/lib.sh"

cube_tris | write_stl >"$WORK/cube.stl"
{ cube_tris; cube_tris 0.5 0.3 0.2; } | write_stl >"$WORK/two_shells.stl"

"$HEXEMBED" info "$WORK/two_shells.stl" >"$WORK/info" 2>"$WORK/err"
rc=$?
[ $rc -eq 0 ] && pass || fail "info on overlapping shells exited $rc: $(cat "$WORK/err")"
grep -q "^self-intersection 12 pairs of triangles cross, the first at (0.75, 0.3, 1) between shell 0 and shell 1" "$WORK/info" \
  && pass || fail "info does not report the crossing: $(cat "$WORK/info")"
"$HEXEMBED" info --json "$WORK/two_shells.stl" >"$WORK/info.json"
/usr/bin/python3 -c 'import json,sys; s=json.load(open(sys.argv[1]))["self_intersections"]; sys.exit(0 if s["crossing_pairs"] == 12 and s["where"] == "between shell 0 and shell 1" and abs(s["first"][2] - 1) < 1e-12 else 1)' \
  "$WORK/info.json" && pass || fail "info --json lacks the crossing: $(head -c 600 "$WORK/info.json")"
"$HEXEMBED" info "$WORK/cube.stl" | grep -q "^self-intersection none" && pass || fail "info on a cube does not say none"

if /usr/bin/python3 -c 'import gmsh' 2>/dev/null; then
  /usr/bin/python3 - "$WORK" <<'PY' >/dev/null 2>&1 || fail "gmsh could not write the STEP files"
import sys, gmsh
d = sys.argv[1]
gmsh.initialize(); gmsh.option.setNumber("General.Terminal", 0)
occ = gmsh.model.occ
occ.addBox(0, 0, 0, 1, 1, 1); occ.addBox(0.9, 0.3, 0, 1, 1, 1); occ.synchronize(); gmsh.write(d + "/overlap.step")
gmsh.clear()
L, g = 10.0, 1e-3  # each face of a 10-box moved out by 1e-4 of its size
def rect(pts):
    p = [occ.addPoint(*q) for q in pts]
    return occ.addPlaneSurface([occ.addCurveLoop([occ.addLine(p[i], p[(i + 1) % 4]) for i in range(4)])])
for k in range(3):
    for side in (-g, L + g):
        def put(u, v):
            q = [u, v]; q.insert(k, side); return tuple(q)
        rect([put(0, 0), put(L, 0), put(L, L), put(0, L)])
occ.synchronize(); gmsh.write(d + "/gapped_faces.step")
# What the gapped faces stand for, and the overlapping pair as --overlaps subtract resolves it (the
# first solid keeps the overlap, the second is cut by it; one shared interface), for hexcheck.
gmsh.clear(); occ.addBox(0, 0, 0, L, L, L); occ.synchronize(); gmsh.write(d + "/box10.step")
gmsh.clear()
a = occ.addBox(0, 0, 0, 1, 1, 1); b = occ.addBox(0.9, 0.3, 0, 1, 1, 1)
cut, _ = occ.cut([(3, b)], [(3, a)], removeTool=False)
occ.fragment([(3, a)], cut); occ.synchronize(); gmsh.write(d + "/subtracted.step")
gmsh.finalize()
PY
  "$HEXEMBED" info "$WORK/overlap.step" --overlaps subtract >"$WORK/info" 2>"$WORK/err" && pass \
    || fail "info --overlaps subtract failed: $(cat "$WORK/err")"
  grep -q "^entities .* 2 volumes" "$WORK/info" && grep -q "^warning  *solid 2 '2' overlapped solid 1 '1' (common volume 0.07 around (0.95, 0.65, 0.5)): cut by it, the overlap stays with solid 1 '1'" "$WORK/info" \
    && pass || fail "info does not list the resolved pair: $(cat "$WORK/info")"
  "$HEXEMBED" info --json "$WORK/overlap.step" --overlaps subtract --overlap-priority 2 >"$WORK/info.json"
  /usr/bin/python3 -c 'import json,sys; r=json.load(open(sys.argv[1]))["resolved_overlaps"]; sys.exit(0 if len(r) == 1 and r[0]["kept"] == "solid 2 '"'2'"'" and abs(r[0]["volume"] - 0.07) < 1e-9 else 1)' \
    "$WORK/info.json" && pass || fail "info --json lacks the resolved pair kept by solid 2: $(head -c 800 "$WORK/info.json")"

  mkdir -p "$WORK/o"
  hexcheck() {  # MESH MODEL: the independent checker at the final stage's thresholds, when it can run
    if [ -n "$SHARED" ] && [ -f "$SHARED/tools/hexcheck.py" ] && /usr/bin/python3 -c 'import gmsh, numpy, scipy' 2>/dev/null; then
      /usr/bin/python3 "$SHARED/tools/hexcheck.py" "$1" --cad "$2" --min-sj 0.2 --max-dist-cells 0.05 >"$WORK/hc" 2>&1 \
        && pass || fail "hexcheck rejects $1 against $2: $(tail -n 5 "$WORK/hc")"
    else
      echo "skip: hexcheck of $1 (../shared/tools/hexcheck.py or numpy/scipy absent)"
    fi
  }
  # Two boxes overlapping by a tenth of their size: --overlaps subtract meshes them, and the mesh is
  # the subtracted assembly's.
  "$HEXEMBED" mesh "$WORK/overlap.step" --overlaps subtract -o "$WORK/o/overlap.msh" --cells 20 -q 2>"$WORK/err" && pass \
    || fail "the overlapping boxes do not mesh with --overlaps subtract: $(cat "$WORK/err")"
  [ -s "$WORK/o/overlap.msh" ] && hexcheck "$WORK/o/overlap.msh" "$WORK/subtracted.step"
  "$HEXEMBED" mesh "$WORK/gapped_faces.step" -o "$WORK/o/box.msh" --cells 8 -q 2>"$WORK/err" && pass \
    || fail "the gapped box does not mesh: $(cat "$WORK/err")"
  [ -s "$WORK/o/box.msh" ] && hexcheck "$WORK/o/box.msh" "$WORK/box10.step"
  "$HEXEMBED" info "$WORK/gapped_faces.step" | grep -q "^warning  *sewed 6 STEP faces into 1 solid(s) at tolerance 0.00173 (0.0001 of the diagonal" \
    && pass || fail "info does not name the sewing tolerance: $("$HEXEMBED" info "$WORK/gapped_faces.step" 2>&1)"
  "$HEXEMBED" check "$WORK/o/box.msh" | grep -q '^PASS' && pass || fail "hexembed check rejects the gapped box's mesh"
else
  echo "skip: python3-gmsh absent (STEP assemblies and face models)"
fi
finish
