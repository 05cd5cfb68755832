#!/usr/bin/env bash
# Bad input, table-driven: every row of the table below is one malformed file (of every format the
# commands read) or one absurd option. Each must end with the exit code of its row, exactly one
# "hexembed: error: ..." line on stderr containing every text of the row's "names" column (the file,
# option or entity at fault), nothing on stdout, and an empty output folder (no file, no temporary).
# Rows that need a file only gmsh's Python module can write (STEP assemblies) are skipped, with a
# message, when it is absent.
source "$(dirname "$0")/lib.sh"
IN="$WORK/in"
OUT="$WORK/out/m.msh"
mkdir -p "$IN"

# ---- Triangle meshes: a closed unit cube (12 triangles, outward) and variants ------------------------
write_obj() {  # triangles on stdin -> OBJ, one vertex line per corner
  awk '{ for (i = 1; i <= 9; i += 3) print "v", $i, $(i+1), $(i+2); n += 3; print "f", n - 2, n - 1, n }'
}
cube_tris | write_stl >"$IN/cube.stl"
cube_tris | head -n 11 | write_stl >"$IN/open.stl"
{ cube_tris; cube_tris 1 1 0; } | write_stl >"$IN/nonmanifold.stl"
cube_tris | sed '3s/^0 0 1/nan 0 1/' | write_stl >"$IN/nan.stl"
# A flat closed pillow: a square split along one diagonal on top and along the other below.
printf '0 0 0 1 0 0 1 1 0\n0 0 0 1 1 0 0 1 0\n1 0 0 0 0 0 0 1 0\n1 0 0 0 1 0 1 1 0\n' | write_stl >"$IN/flat.stl"
{ cube_tris; cube_tris 0.5 0.3 0.2; } | write_stl >"$IN/two_shells.stl"
cube_tris | head -n 3 | write_stl >"$IN/three.stl"
printf 'solid t\nendsolid t\n' >"$IN/nothing.stl"
cube_tris | write_stl | sed '5s/.*/vertex 1 x 2/' >"$IN/badvertex.stl"
{ printf '%080d' 0; printf '\x0c\x00\x00\x00'; head -c 250 /dev/zero; } >"$IN/truncated_binary.stl"
cube_tris | write_obj | sed '$s/.*/f 1 2 99/' >"$IN/range.obj"
cube_tris | write_obj | sed '1s/.*/v 0 abc 0/' >"$IN/badnumber.obj"
cube_tris | write_obj | sed '$s/.*/f 0 1 2/' >"$IN/zeroindex.obj"
cube_tris | head -n 11 | write_obj >"$IN/open.obj"
{ cube_tris; cube_tris 0.5 0.3 0.2; } | write_obj >"$IN/two_shells.obj"
off_cube() {
  printf 'OFF\n8 12 0\n'
  for k in 0 1 2 3 4 5 6 7; do echo "$((k & 1)) $(((k >> 1) & 1)) $(((k >> 2) & 1))"; done
  printf '3 0 2 3\n3 0 3 1\n3 4 5 7\n3 4 7 6\n3 0 1 5\n3 0 5 4\n3 2 6 7\n3 2 7 3\n3 0 4 6\n3 0 6 2\n3 1 3 7\n3 1 7 5\n'
}
off_cube | sed '1s/.*/OFX/' >"$IN/badheader.off"
off_cube | head -n 14 >"$IN/truncated.off"
off_cube | sed '$s/.*/3 1 7 99/' >"$IN/range.off"
off_cube | sed '2s/.*/-8 12 0/' >"$IN/negative.off"
ply_head() { printf 'ply\nformat %s 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\nelement face 12\nproperty list uchar int vertex_indices\n' "$1"; }
{ ply_head ascii; off_cube | tail -n 20; } | sed '/^3 /s/^/X/' >"$IN/noend.ply"
{ ply_head binary_little_endian; echo end_header; head -c 40 /dev/zero; } >"$IN/truncated.ply"
{ ply_head xml; echo end_header; } >"$IN/badformat.ply"
{ ply_head ascii; echo end_header; off_cube | sed -n '3,10p'; off_cube | tail -n 12 | sed '1s/^3 /200 /'; } >"$IN/listcount.ply"

# ---- CAD files ---------------------------------------------------------------------------------------
: >"$IN/empty.step"
echo "not a model" >"$IN/model.xyz"
echo "not a model" >"$IN/noextension"
mkdir -p "$IN/folder.stl"
awk 'BEGIN { srand(7); for (i = 0; i < 3000; i++) printf "%c", int(rand() * 94) + 32 }' >"$IN/garbled.step"
n=$(wc -c <"$SRC/examples/lbracket.step")
head -c $((n * 6 / 10)) "$SRC/examples/lbracket.step" >"$IN/truncated.step"
step_text() {  # the DATA section on stdin -> a STEP file
  printf "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION((''),'2;1');\nFILE_NAME('','',(''),(''),'','','');\nFILE_SCHEMA(('AUTOMOTIVE_DESIGN'));\nENDSEC;\nDATA;\n"
  cat
  printf "ENDSEC;\nEND-ISO-10303-21;\n"
}
printf "#1=CARTESIAN_POINT('',(0.,0.,0.));\n#1=CARTESIAN_POINT('',(1.,0.,0.));\n" | step_text >"$IN/twice.step"
printf "#2=ORIENTED_EDGE('',*,*,#3,.T.);\n#3=EDGE_LOOP('',(#2));\n" | step_text >"$IN/cycle.step"
printf "#99999999999=CARTESIAN_POINT('',(0.,0.,0.));\n" | step_text >"$IN/bignumber.step"
printf "#1=CARTESIAN_POINT('',(0.,0.,0.));\n" | step_text >"$IN/nosolid.step"
awk 'BEGIN { srand(3); for (i = 0; i < 2000; i++) printf "%c", int(rand() * 94) + 32 }' >"$IN/garbled.igs"
echo "no topology here" >"$IN/garbled.brep"
printf 'DBRep_DrawableShape\n\nCASCADE Topology V1, (c) Matra-Datavision\nLocations 1\nnonsense\n' >"$IN/damaged.brep"
gmsh_ok=0
if /usr/bin/python3 -c 'import gmsh' 2>/dev/null; then
  # Two boxes overlapping by a tenth; a box inside another; a box's six faces moved apart by 1e-2 of it.
  /usr/bin/python3 - "$IN" <<'PY' >/dev/null 2>&1 && gmsh_ok=1
import sys, gmsh
d = sys.argv[1]
gmsh.initialize(); gmsh.option.setNumber("General.Terminal", 0)
occ = gmsh.model.occ
occ.addBox(0, 0, 0, 1, 1, 1); occ.addBox(0.9, 0.3, 0, 1, 1, 1); occ.synchronize(); gmsh.write(d + "/overlap.step")
gmsh.clear(); occ.addBox(0, 0, 0, 4, 4, 4); occ.addBox(1, 1, 1, 1, 1, 1); occ.synchronize(); gmsh.write(d + "/nested.step")
gmsh.clear()
L, g = 10.0, 0.1
def rect(pts):
    p = [occ.addPoint(*q) for q in pts]
    return occ.addPlaneSurface([occ.addCurveLoop([occ.addLine(p[i], p[(i + 1) % 4]) for i in range(4)])])
for k in range(3):
    for side in (-g, L + g):
        def put(u, v):
            q = [u, v]; q.insert(k, side); return tuple(q)
        rect([put(0, 0), put(L, 0), put(L, L), put(0, L)])
occ.synchronize(); gmsh.write(d + "/gapped_faces.step")
gmsh.finalize()
PY
fi

# ---- Meshes for `hexembed check` -------------------------------------------------------------------
"$HEXEMBED" mesh "$IN/cube.stl" -o "$IN/good.msh" --cells 4 --stage base -q || fail "cannot make a mesh to damage"
n=$(wc -c <"$IN/good.msh")
head -c $((n / 2)) "$IN/good.msh" >"$IN/truncated.msh"
sed 's/\$Nodes/$Nodez/' "$IN/good.msh" >"$IN/garbled.msh"
printf '$MeshFormat\n2.2 0 8\n$EndMeshFormat\n' >"$IN/version2.msh"

# ---- The table ----------------------------------------------------------------------------------------
# name | exit | names (texts separated by ';') | condition (gmsh: needs the gmsh files; vmem=KB) | arguments
trim() {
  local s="$1"
  s="${s#"${s%%[![:space:]]*}"}"
  printf '%s' "${s%"${s##*[![:space:]]}"}"
}
rows=0
while IFS='|' read -r name code must cond args; do
  name=$(trim "$name") code=$(trim "$code") must=$(trim "$must") cond=$(trim "$cond")
  [ -z "$name" ] && continue
  rows=$((rows + 1))
  if [ "$cond" = gmsh ] && [ "$gmsh_ok" -ne 1 ]; then
    echo "skip: $name (python3-gmsh absent)"
    continue
  fi
  eval "set -- $args"
  if [[ "$cond" == vmem=* ]] && [ -n "${ASAN_OPTIONS:-}" ]; then
    echo "skip: $name (AddressSanitizer reserves more address space than ulimit -v allows)"
    continue
  fi
  if [[ "$cond" == vmem=* ]]; then
    ( failures=0; ulimit -v "${cond#vmem=}"; expect_exit "$code" "$name" "$must" "$@"; exit $failures )
    [ $? -eq 0 ] && pass || failures=$((failures + 1))
  else
    expect_exit "$code" "$name" "$must" "$@"
  fi
done <<'TABLE'
empty STEP file                  | 2 | empty.step                         |        | mesh $IN/empty.step -o $OUT --cells 10
missing file                     | 2 | nothere.step;no such file          |        | mesh $IN/nothere.step -o $OUT --cells 10
unknown extension                | 2 | model.xyz;unknown format           |        | mesh $IN/model.xyz -o $OUT --cells 10
no extension                     | 2 | noextension                        |        | mesh $IN/noextension -o $OUT --cells 10
a folder for a model             | 2 | folder.stl;directory               |        | mesh $IN/folder.stl -o $OUT --cells 10
garbled STEP                     | 2 | garbled.step                       |        | mesh $IN/garbled.step -o $OUT --cells 10
truncated STEP                   | 2 | truncated.step;truncated           |        | mesh $IN/truncated.step -o $OUT --cells 10
STEP entity defined twice        | 2 | twice.step;#1 is defined twice     |        | mesh $IN/twice.step -o $OUT --cells 10
STEP reference cycle             | 2 | cycle.step;refers to itself        |        | mesh $IN/cycle.step -o $OUT --cells 10
STEP entity number out of range  | 2 | bignumber.step;out of range        |        | mesh $IN/bignumber.step -o $OUT --cells 10
STEP without a shape             | 2 | nosolid.step                       |        | mesh $IN/nosolid.step -o $OUT --cells 10
STEP solids overlapping          | 2 | overlap.step;solid 1;solid 2;common volume is 0.07;around (0.95, 0.65, 0.5) | gmsh | mesh $IN/overlap.step -o $OUT --cells 10
STEP solid inside another        | 2 | nested.step;solid 1;solid 2;overlap | gmsh  | mesh $IN/nested.step -o $OUT --cells 10
subtract: a solid would vanish   | 2 | nested.step;solid 2;lies inside solid 1 | gmsh | info $IN/nested.step --overlaps subtract
subtract: unknown priority name  | 2 | overlap.step;no solid is named 'bolt' | gmsh | info $IN/overlap.step --overlaps subtract --overlap-priority bolt
STEP faces that do not close     | 2 | gapped_faces.step;do not close a solid;24 free edges of total length 240;the first at | gmsh | mesh $IN/gapped_faces.step -o $OUT --cells 10
garbled IGES                     | 2 | garbled.igs                        |        | mesh $IN/garbled.igs -o $OUT --cells 10
not a BREP file                  | 2 | garbled.brep;not a BREP file       |        | mesh $IN/garbled.brep -o $OUT --cells 10
damaged BREP file                | 2 | damaged.brep                       |        | mesh $IN/damaged.brep -o $OUT --cells 10
open STL                         | 2 | open.stl;open mesh                 |        | mesh $IN/open.stl -o $OUT --cells 10
non-manifold STL (cubes on an edge) | 2 | nonmanifold.stl;non-manifold    |        | mesh $IN/nonmanifold.stl -o $OUT --cells 10
NaN coordinate                   | 2 | nan.stl                            |        | mesh $IN/nan.stl -o $OUT --cells 10
zero-volume STL                  | 2 | flat.stl;zero volume               |        | mesh $IN/flat.stl -o $OUT --cells 10
two overlapping shells (STL)     | 2 | two_shells.stl;self-intersect;between shell 0 and shell 1 | | mesh $IN/two_shells.stl -o $OUT --cells 10
three triangles                  | 2 | three.stl;at least 4               |        | mesh $IN/three.stl -o $OUT --cells 10
STL without a triangle           | 2 | nothing.stl                        |        | mesh $IN/nothing.stl -o $OUT --cells 10
STL vertex not a number          | 2 | badvertex.stl;line 5               |        | mesh $IN/badvertex.stl -o $OUT --cells 10
truncated binary STL             | 2 | truncated_binary.stl               |        | mesh $IN/truncated_binary.stl -o $OUT --cells 10
OBJ index out of range           | 2 | range.obj;99                       |        | mesh $IN/range.obj -o $OUT --cells 10
OBJ coordinate not a number      | 2 | badnumber.obj;line 1               |        | mesh $IN/badnumber.obj -o $OUT --cells 10
OBJ index zero                   | 2 | zeroindex.obj                      |        | mesh $IN/zeroindex.obj -o $OUT --cells 10
open OBJ                         | 2 | open.obj;open mesh                 |        | mesh $IN/open.obj -o $OUT --cells 10
two overlapping shells (OBJ)     | 2 | two_shells.obj;self-intersect      |        | mesh $IN/two_shells.obj -o $OUT --cells 10
OFF bad header                   | 2 | badheader.off                      |        | mesh $IN/badheader.off -o $OUT --cells 10
truncated OFF                    | 2 | truncated.off                      |        | mesh $IN/truncated.off -o $OUT --cells 10
OFF index out of range           | 2 | range.off;99                       |        | mesh $IN/range.off -o $OUT --cells 10
OFF negative count               | 2 | negative.off                       |        | mesh $IN/negative.off -o $OUT --cells 10
PLY header without end_header    | 2 | noend.ply                          |        | mesh $IN/noend.ply -o $OUT --cells 10
truncated binary PLY             | 2 | truncated.ply                      |        | mesh $IN/truncated.ply -o $OUT --cells 10
PLY unknown format               | 2 | badformat.ply;xml                  |        | mesh $IN/badformat.ply -o $OUT --cells 10
PLY list count beyond the data   | 2 | listcount.ply                      |        | mesh $IN/listcount.ply -o $OUT --cells 10
info: missing file               | 2 | nothere.stl;no such file           |        | info $IN/nothere.stl
check: truncated MSH             | 2 | truncated.msh                      |        | check $IN/truncated.msh
check: garbled MSH               | 2 | garbled.msh                        |        | check $IN/garbled.msh
check: MSH version 2             | 2 | version2.msh                       |        | check $IN/version2.msh
check: not a mesh                | 2 | garbled.step                       |        | check $IN/garbled.step
check: missing mesh              | 2 | nothere.msh                        |        | check $IN/nothere.msh
check: unreadable model          | 2 | garbled.step                       |        | check $IN/good.msh --cad $IN/garbled.step
absurd resolution                | 2 | cells                              |        | mesh $IN/cube.stl -o $OUT --cell-size 1e-9
too little memory                | 2 | memory                             | vmem=3000000 | mesh $IN/cube.stl -o $OUT --cells 1000
zero cells                       | 2 | --cells                            |        | mesh $IN/cube.stl -o $OUT --cells 0
negative cell size               | 2 | --cell-size                        |        | mesh $IN/cube.stl -o $OUT --cell-size -1
both sizes                       | 2 | --cell                             |        | mesh $IN/cube.stl -o $OUT --cells 10 --cell-size 0.1
feature angle beyond 180         | 2 | --feature-angle                    |        | mesh $IN/cube.stl -o $OUT --feature-angle 200
unknown method                   | 2 | --method;nonsense                  |        | mesh $IN/cube.stl -o $OUT --method nonsense
unknown overlap policy           | 2 | --overlaps;bogus                   |        | mesh $IN/cube.stl -o $OUT --overlaps bogus
priority without --overlaps      | 2 | --overlap-priority                 |        | mesh $IN/cube.stl -o $OUT --overlap-priority a
placement out of range           | 2 | --placement                        |        | mesh $IN/cube.stl -o $OUT --cells 10 --placement 9
quality beyond 1                 | 2 | --min-quality                      |        | mesh $IN/cube.stl -o $OUT --min-quality 3
negative thread count            | 2 | --threads                          |        | mesh $IN/cube.stl -o $OUT --threads -2
cell budget too small            | 2 | --cell-budget                      |        | mesh $IN/cube.stl -o $OUT --cell-budget 5
zero deflection                  | 2 | --deflection                       |        | mesh $IN/cube.stl -o $OUT --deflection 0
negative smoothing sweeps        | 2 | --max-iterations                   |        | mesh $IN/cube.stl -o $OUT --max-iterations -1
zero time limit                  | 2 | --time-limit                       |        | mesh $IN/cube.stl -o $OUT --time-limit 0
time limit not a number          | 2 | --time-limit;soon                  |        | mesh $IN/cube.stl -o $OUT --time-limit soon
unknown output format            | 2 | x.docx                             |        | mesh $IN/cube.stl -o $WORK/out/x.docx --cells 10
missing output folder            | 2 | nowhere                            |        | mesh $IN/cube.stl -o $WORK/out/nowhere/x.msh --cells 10
no output                        | 2 | --output                           |        | mesh $IN/cube.stl --cells 10
unknown option                   | 2 | --bogus                            |        | mesh $IN/cube.stl -o $OUT --bogus
unknown subcommand               | 2 | mesch                              |        | mesch $IN/cube.stl -o $OUT
no subcommand                    | 2 | subcommand                         |        |
TABLE
echo "$rows rows"
[ "$rows" -ge 40 ] && pass || fail "the table has $rows rows, fewer than 40"
finish
