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
