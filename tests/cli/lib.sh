# Shared helpers for the command-line tests. Each test script is run as: test_x.sh HEXEMBED SHARED_DIR SOURCE_DIR
set -u
HEXEMBED="$1"
SHARED="${2:-}"
SRC="${3:-}"
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
failures=0
passes=0

fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
pass() { passes=$((passes + 1)); }

# Triangle models written by the tests: a cube as triangle lines, and ASCII STL from such lines.
cube_tris() {  # "ax ay az bx by bz cx cy cz" per triangle, cube at (ox, oy, oz) with side s
  local ox="${1:-0}" oy="${2:-0}" oz="${3:-0}" s="${4:-1}"
  awk -v ox="$ox" -v oy="$oy" -v oz="$oz" -v s="$s" '{ for (i = 1; i <= 9; i += 3) printf "%g %g %g ", ox + s * $i, oy + s * $(i+1), oz + s * $(i+2); print "" }' <<'T'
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
write_stl() {  # "ax ay az bx by bz cx cy cz" lines on stdin -> ASCII STL
  echo "solid t"
  while read -r ax ay az bx by bz cx cy cz; do
    [ -z "$ax" ] && continue
    printf 'facet normal 0 0 0\nouter loop\nvertex %s %s %s\nvertex %s %s %s\nvertex %s %s %s\nendloop\nendfacet\n' \
      "$ax" "$ay" "$az" "$bx" "$by" "$bz" "$cx" "$cy" "$cz"
  done
  echo "endsolid t"
}

# expect_exit CODE NAME TEXTS ARGS...: exit CODE, exactly one stderr line "hexembed: error: ..."
# containing each of TEXTS (separated by ';'; the file, option or entity to name), nothing on stdout,
# and no file (not even a temporary one) left in $WORK/out.
expect_exit() {
  local code="$1" name="$2" texts="$3"
  shift 3
  rm -rf "$WORK/out"
  mkdir -p "$WORK/out"
  "$HEXEMBED" "$@" >"$WORK/stdout" 2>"$WORK/stderr"
  local rc=$?
  local lines
  lines=$(wc -l <"$WORK/stderr")
  if [ "$rc" -ne "$code" ]; then fail "$name: exit code $rc, expected $code ($(head -c 300 "$WORK/stderr"))"; return; fi
  if [ "$lines" -ne 1 ]; then fail "$name: $lines lines on stderr, expected one: $(head -c 300 "$WORK/stderr")"; return; fi
  if ! grep -q "^hexembed: error: " "$WORK/stderr"; then fail "$name: stderr is not an error line: $(cat "$WORK/stderr")"; return; fi
  local text
  IFS=';' read -ra wanted <<<"$texts"
  for text in "${wanted[@]}"; do
    if ! grep -qF -- "$text" "$WORK/stderr"; then fail "$name: the error does not name '$text': $(cat "$WORK/stderr")"; return; fi
  done
  if [ -s "$WORK/stdout" ]; then fail "$name: wrote to stdout"; return; fi
  if [ -n "$(ls -A "$WORK/out")" ]; then fail "$name: left files behind: $(ls -A "$WORK/out")"; return; fi
  echo "ok: $name -> $(cat "$WORK/stderr")"
  pass
}

finish() {
  echo "$passes passed, $failures failed"
  [ "$failures" -eq 0 ]
}
