#!/usr/bin/env bash
# Meshes models with hexembed and judges each mesh with the independent checker
# ../shared/tools/hexcheck.py, printing one table row per run:
#   scripts/acceptance.sh [--method M] [--stage base|final] [--cells "20 40 80"|auto] [--extra "--align"] MODEL...
# The final stage is judged with --min-sj 0.2 --max-dist-cells 0.05 (the completion acceptance);
# with it the table also gives the min and mean scaled Jacobian hexcheck measured.
# Needs build/hexembed (or $HEXEMBED) and /usr/bin/python3 with gmsh, numpy, scipy.
set -u
cd "$(dirname "$0")/.."
method=embed
stage=base
cells="20 40 80"
extra=""
while [ $# -gt 0 ]; do
  case "$1" in
    --method) method="$2"; shift 2 ;;
    --cells) cells="$2"; shift 2 ;;
    --stage) stage="$2"; shift 2 ;;
    --extra) extra="$2"; shift 2 ;;
    *) break ;;
  esac
done
checker=../shared/tools/hexcheck.py
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf '%-34s %-16s %6s %9s %7s %-6s %-5s %s\n' model method cells hexes seconds exit check "first finding"
for model in "$@"; do
  for n in $cells; do
    name=$(basename "$model")
    args=(mesh "$model" -o "$out/m.msh" --method "$method" --stage "$stage" --write-failed -q)
    [ "$n" != auto ] && args+=(--cells "$n")
    start=$(date +%s.%N)
    "${HEXEMBED:-./build/hexembed}" "${args[@]}" $extra >"$out/log" 2>&1
    rc=$?
    secs=$(echo "$(date +%s.%N) - $start" | bc)
    if [ -f "$out/m.msh" ]; then
      judge=()
      [ "$stage" = final ] && judge=(--min-sj 0.2 --max-dist-cells 0.05 --json)
      /usr/bin/python3 "$checker" "$out/m.msh" --cad "$model" "${judge[@]}" >"$out/check" 2>&1
      verdict=$(tail -n 1 "$out/check" | cut -d' ' -f1)
      hexes=$(tail -n 1 "$out/check" | sed -n 's/.*hexes=\([0-9]*\).*/\1/p')
      first=$(grep -m1 '^FAIL ' "$out/check" | cut -c6-90)
      if [ "$stage" = final ]; then
        sjs=$(grep -m1 '^{' "$out/check" | /usr/bin/python3 -c 'import json,sys; f=json.load(sys.stdin); print("min %.3f mean %.3f" % (f.get("min_scaled_jacobian",0), f.get("mean_scaled_jacobian",0)))' 2>/dev/null)
        first="$sjs${first:+; $first}"
      fi
    else
      verdict="-"; hexes=0; first=$(head -n 1 "$out/log" | cut -c1-90)
    fi
    [ -z "$first" ] && [ "$rc" -ne 0 ] && first=$(grep -m1 -v '^$' "$out/log" | cut -c1-90)
    printf '%-34s %-16s %6s %9s %7.2f %-6s %-5s %s\n' "$name" "$method$extra" "$n" "${hexes:-0}" "$secs" "$rc" "$verdict" "$first"
    rm -f "$out/m.msh"
  done
done
