#!/usr/bin/env bash
# Checks that two hexembed binaries give byte-identical CLI outputs (a refactoring must not change them):
#   scripts/compare_cli.sh OLD_BINARY NEW_BINARY [CASE_FILTER]
# For every case below both binaries run `hexembed mesh` with the same options; compared with cmp are
# the exit code, the mesh files (.msh always; .exo, .inp and .vtu where the case asks), stderr with
# the figures that are times stripped, and the --report JSON without its time and memory fields.
# Prints one line per case (same / DIFFERENT: what) and exits 1 when any case differs; with KEEP=DIR
# the runs are kept in DIR (to look at a difference).
# Models come from ../shared/models (skipped with a message when absent); CASE_FILTER (a grep -E
# pattern) picks cases by name.
set -u
cd "$(dirname "$0")/.."
old=$(realpath "$1")
new=$(realpath "$2")
filter="${3:-.}"
[ -d ../shared/models ] || { echo "skip: ../shared/models absent"; exit 0; }
shared=$(realpath ../shared/models)
examples=$(realpath examples)
if [ -n "${KEEP:-}" ]; then
  work=$(realpath -m "$KEEP")
  mkdir -p "$work"
else
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
fi

# The report without what varies from run to run: stage and total seconds, peak memory.
normalise_report() {
  /usr/bin/python3 - "$1" <<'EOF'
import json, sys
def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if k not in ("seconds", "total_seconds", "peak_memory_bytes")}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x
print(json.dumps(strip(json.load(open(sys.argv[1]))), indent=1, sort_keys=True))
EOF
}

# run BINARY DIR FORMATS ARGS...: one run in DIR (mesh files m.<fmt>, r.json, err, rc), the outputs
# named relative to it so that both binaries print the same names.
run() {
  local bin="$1" dir="$2" formats="$3"
  shift 3
  mkdir -p "$dir"
  local outs=()
  for f in $formats; do outs+=(-o "m.$f"); done
  (cd "$dir" && "$bin" mesh "$@" "${outs[@]}" --report r.json --threads 2 >out 2>err.raw; echo $? >rc)
  # Times printed by the CLI (none today; kept for safety): "1.23 s" style figures.
  sed -E 's/[0-9]+(\.[0-9]+)? ?s\b/<time>/g' "$dir/err.raw" >"$dir/err"
  [ -f "$dir/r.json" ] && normalise_report "$dir/r.json" >"$dir/report"
}

differences=0
# compare NAME FORMATS ARGS...
compare() {
  local name="$1" formats="$2"
  shift 2
  echo "$name" | grep -qE -- "$filter" || return 0
  local a="$work/$name/old" b="$work/$name/new"
  run "$old" "$a" "$formats" "$@"
  run "$new" "$b" "$formats" "$@"
  local diff=()
  for f in rc out err report; do
    if [ -f "$a/$f" ] || [ -f "$b/$f" ]; then cmp -s "$a/$f" "$b/$f" || diff+=("$f"); fi
  done
  local written=""
  for f in $formats; do
    if [ -f "$a/m.$f" ] || [ -f "$b/m.$f" ]; then
      cmp -s "$a/m.$f" "$b/m.$f" || diff+=("m.$f")
      written+=" $f"
    fi
  done
  if [ ${#diff[@]} -eq 0 ]; then
    echo "same       $name (exit $(cat "$a/rc"); compared: exit, stderr, report${written:+, mesh$written})"
  else
    echo "DIFFERENT  $name: ${diff[*]}"
    differences=$((differences + 1))
  fi
}

for model in "$shared"/paper/*.step; do
  m=$(basename "$model" .step)
  compare "$m-base" "msh" "$model" --cells 20 --stage base
  compare "$m-final" "msh" "$model" --cells 20
done
compare asi_box-default "msh exo inp vtu" "$shared/visible/asi_box-corner-cut-fillet.stp"
compare asi_obstructed-hole-default "msh" "$shared/visible/asi_obstructed-hole.step"
compare c2d_two_joined_cubes-default "msh exo" "$shared/visible/c2d_test_two_joined_cubes.brep"
compare cino_cube_minus_sphere-default "msh" "$shared/visible/cino_cube_minus_sphere.obj"
# Paths the cases above may not take: inverted hexes (no sheets), placements given up (notes), every
# placement failing (the best failure kept), a baseline, one placement, a centred and an aligned grid, binary MSH, the automatic resolution with a
# small budget, a failed mesh written.
compare pyramid4-no-sheets "msh" "$shared/paper/pyramid4.step" --cells 10 --pillow none
compare pyramid4-7cells-base "msh" "$examples/pyramid4.step" --cells 7 --stage base
compare cshape-8cells-final "msh" "$examples/cshape.step" --cells 8
compare cshape-inout "msh vtu" "$shared/paper/cshape.step" --cells 20 --method inout-intersect
compare two_boxes-placement1 "msh" "$shared/paper/two_boxes.step" --cells 20 --placement 1
compare box_tilted-align "msh" "$shared/paper/box_tilted.step" --cells 20 --align --centre-grid
compare cylinder-binary-budget "msh" "$shared/paper/cylinder.step" --binary --cell-budget 20000
compare gmsh_part-20cells-every-placement-fails "msh" "$shared/visible/gmsh_part.step" --cells 20
compare gmsh_Angled-20cells-every-placement-fails "msh" "$shared/visible/gmsh_Angled.step" --cells 20 --write-failed
compare pyramid7-write-failed "msh" "$shared/paper/pyramid7.step" --cells 20 --stage base --write-failed
# compare_command NAME ARGS...: any command line (stdout, stderr and exit code compared).
compare_command() {
  local name="$1"
  shift
  echo "$name" | grep -qE -- "$filter" || return 0
  local a="$work/$name/old" b="$work/$name/new"
  mkdir -p "$a" "$b"
  (cd "$a" && "$old" "$@" >out 2>err; echo $? >>out)
  (cd "$b" && "$new" "$@" >out 2>err; echo $? >>out)
  if cmp -s "$a/out" "$b/out" && cmp -s "$a/err" "$b/err"; then
    echo "same       $name (exit $(tail -n 1 "$a/out"); compared: exit, stdout, stderr)"
  else
    echo "DIFFERENT  $name"
    differences=$((differences + 1))
  fi
}
# `hexembed info`, text and JSON; the help; an error after the resolution's note.
compare_info() {
  local name="$1"
  shift
  compare_command "info-$name" info "$@"
}
compare_info pyramid7 "$shared/paper/pyramid7.step"
compare_info pyramid7-json "$shared/paper/pyramid7.step" --json
compare_info cshape-json "$shared/paper/cshape.step" --json
compare_info hinge "$shared/visible/netgen_hinge.stl" --feature-angle 40
compare_info hinge-json "$shared/visible/netgen_hinge.stl" --json
compare_info missing "$shared/paper/none.step"
compare_command help-mesh mesh --help
compare_command placement-does-not-apply mesh "$examples/two_boxes.step" -o x.msh --centre-grid --placement 2
echo "$differences cases differ"
[ "$differences" -eq 0 ]
