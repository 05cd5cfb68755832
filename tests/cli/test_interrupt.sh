#!/usr/bin/env bash
# Interruption and limits (issue 17, item 6): SIGINT and SIGTERM in the middle of a long run end it
# with exit 130 and 143, one error line naming the signal and the stage reached, and nothing in the
# output folder (no mesh, no report, no temporary file); --time-limit ends it with exit 1 and the
# stage reached, nothing written; a limit the run stays under changes nothing.
source "$(dirname "$0")/lib.sh"
# Job control, so that the background run gets SIGINT as a terminal would send it (without it, bash
# starts background jobs with SIGINT ignored, which hexembed keeps ignoring, as programs do).
set -m
MODEL="$SRC/examples/lbracket.step"
[ -f "$MODEL" ] || { echo "missing $MODEL"; exit 1; }

# A run of many seconds (160 cells along the bracket), stopped after $2 seconds by signal $1.
interrupt() {
  local sig="$1" after="$2" code="$3" word="$4"
  rm -rf "$WORK/out"
  mkdir -p "$WORK/out"
  "$HEXEMBED" mesh "$MODEL" -o "$WORK/out/m.msh" -o "$WORK/out/m.vtu" --report "$WORK/out/r.json" --cells 160 -q \
    >"$WORK/stdout" 2>"$WORK/stderr" &
  local pid=$!
  # From the moment hexembed catches the signal (its handlers are installed once the options are
  # parsed; before that the default action would end it without a word).
  local bit=16384 i
  [ "$sig" = INT ] && bit=2
  for i in $(seq 400); do
    local mask
    mask=$(awk '/^SigCgt/ { print $2 }' "/proc/$pid/status" 2>/dev/null)
    [ -n "$mask" ] && (( (16#$mask & bit) != 0 )) && break
    sleep 0.05
  done
  sleep "$after"
  kill -s "$sig" "$pid"
  local t0 rc
  t0=$(date +%s)
  wait "$pid"
  rc=$?
  local took=$(($(date +%s) - t0))
  if [ "$rc" -ne "$code" ]; then fail "$sig: exit code $rc, expected $code: $(cat "$WORK/stderr")"; return; fi
  if [ "$(wc -l <"$WORK/stderr")" -ne 1 ]; then fail "$sig: not one line on stderr: $(cat "$WORK/stderr")"; return; fi
  if ! grep -q "^hexembed: error: $word (SIG$sig) in stage '[^']*'; no output written$" "$WORK/stderr"; then
    fail "$sig: unexpected message: $(cat "$WORK/stderr")"; return
  fi
  if [ -n "$(ls -A "$WORK/out")" ]; then fail "$sig: left files behind: $(ls -A "$WORK/out")"; return; fi
  [ "$took" -le 30 ] || { fail "$sig: the run took ${took} s to stop"; return; }
  echo "ok: $sig after $after s -> $(cat "$WORK/stderr") (stopped in ${took} s)"
  pass
}
interrupt INT 2 130 interrupted
interrupt TERM 2 143 terminated
# Early: during the import or the embedding.
interrupt INT 0.5 130 interrupted

# --time-limit: exit 1 with the stage reached, nothing written.
expect_exit 1 "time limit" "time limit of 1.5 s reached in stage '" \
  mesh "$MODEL" -o "$WORK/out/m.msh" --report "$WORK/out/r.json" --cells 160 -q --time-limit 1.5
# A limit the run stays under: the same bytes as without one.
mkdir -p "$WORK/o"
"$HEXEMBED" mesh "$MODEL" -o "$WORK/o/a.msh" --cells 10 -q && "$HEXEMBED" mesh "$MODEL" -o "$WORK/o/b.msh" --cells 10 -q \
  --time-limit 600 && cmp -s "$WORK/o/a.msh" "$WORK/o/b.msh" && pass || fail "--time-limit 600 changed the mesh"
finish
