#!/usr/bin/env bash
# The C++ package as a user takes it: `cmake --install` of this build into a temporary prefix, then
# examples/consumer (a project outside the tree, find_package(hexembed CONFIG)) configured and built against
# it alone, and run on examples/pyramid4.step. The consumer must report a valid mesh with the B-Rep's entity
# counts, every entity owning mesh entities, and the MSH it writes must pass `hexembed check --cad` (the
# verifier matching the mesh against the model by geometry, apart from the library call that made it).
# Usage: test_install.sh BUILD_DIR SOURCE_DIR HEXEMBED
set -u
BUILD="$1" SRC="$2" HEXEMBED="$3"
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

cmake --install "$BUILD" --prefix "$WORK/prefix" >"$WORK/install.log" 2>&1 || fail "cmake --install: $(tail -5 "$WORK/install.log")"
for f in lib/cmake/hexembed/hexembed-config.cmake lib/cmake/hexembed/hexembed-targets.cmake \
         include/hexembed/pipeline/mesh_model.hpp include/hexembed/core/errors.hpp lib/libhexembed_pipeline.a bin/hexembed; do
  [ -e "$WORK/prefix/$f" ] || fail "not installed: $f"
done
echo "ok: installed $(find "$WORK/prefix" -type f | wc -l) files"

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
# Only the prefix: nothing of the build or source tree is visible to the consumer but its own folder.
cmake -S "$SRC/examples/consumer" -B "$WORK/consumer" "${generator[@]}" "${launcher[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$WORK/prefix" >"$WORK/configure.log" 2>&1 || fail "configure: $(tail -20 "$WORK/configure.log")"
grep -q "hexembed_DIR:PATH=$WORK/prefix/lib/cmake/hexembed" "$WORK/consumer/CMakeCache.txt" \
  || fail "the consumer did not find the installed package: $(grep hexembed_DIR "$WORK/consumer/CMakeCache.txt")"
cmake --build "$WORK/consumer" >"$WORK/build.log" 2>&1 || fail "build: $(tail -30 "$WORK/build.log")"
echo "ok: examples/consumer built against $WORK/prefix"

"$WORK/consumer/mesh_part" "$SRC/examples/pyramid4.step" "$WORK/pyramid4.msh" 10 >"$WORK/out" 2>&1
rc=$?
cat "$WORK/out"
[ $rc -eq 0 ] || fail "mesh_part exited $rc"
grep -q "^brep: 5 vertices, 8 curves, 5 surfaces, 1 volumes$" "$WORK/out" || fail "not the pyramid's entity counts"
grep -q "^entities owning no mesh entity: 0; verified: yes; valid: yes$" "$WORK/out" || fail "not a valid mesh"
"$HEXEMBED" check "$WORK/pyramid4.msh" --cad "$SRC/examples/pyramid4.step" >"$WORK/check" 2>&1
grep -q '^PASS' "$WORK/check" || fail "hexembed check rejects the consumer's mesh: $(tail -5 "$WORK/check")"
echo "ok: the consumer's mesh passes hexembed check --cad"
