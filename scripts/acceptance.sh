#!/usr/bin/env bash
# Meshes models with hexembed and judges each mesh with the independent checker
# ../shared/tools/hexcheck.py, printing one table row per run:
#   scripts/acceptance.sh [--method M] [--cells "20 40 80"] [--extra "--align"] MODEL...
# Needs build/hexembed and /usr/bin/python3 with gmsh, numpy, scipy.
set -u
cd "$(dirname "$0")/.."
method=embed
cells="20 40 80"
extra=""
while [ $# -gt 0 ]; do
  case "$1" in
    --method) method="$2"; shift 2 ;;
    --cells) cells="$2"; shift 2 ;;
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
    args=(mesh "$model" -o "$out/m.msh" --method "$method" --stage base --write-failed -q)
    [ "$n" != auto ] && args+=(--cells "$n")
    start=$(date +%s.%N)
    ./build/hexembed "${args[@]}" $extra >"$out/log" 2>&1
    rc=$?
    secs=$(echo "$(date +%s.%N) - $start" | bc)
    if [ -f "$out/m.msh" ]; then
      /usr/bin/python3 "$checker" "$out/m.msh" --cad "$model" >"$out/check" 2>&1
      verdict=$(tail -n 1 "$out/check" | cut -d' ' -f1)
      hexes=$(tail -n 1 "$out/check" | sed -n 's/.*hexes=\([0-9]*\).*/\1/p')
      first=$(grep -m1 '^FAIL ' "$out/check" | cut -c6-90)
    else
      verdict="-"; hexes=0; first=$(head -n 1 "$out/log" | cut -c1-90)
    fi
    [ -z "$first" ] && [ "$rc" -ne 0 ] && first=$(grep -m1 -v '^$' "$out/log" | cut -c1-90)
    printf '%-34s %-16s %6s %9s %7.2f %-6s %-5s %s\n' "$name" "$method$extra" "$n" "${hexes:-0}" "$secs" "$rc" "$verdict" "$first"
    rm -f "$out/m.msh"
  done
done
