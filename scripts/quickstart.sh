#!/usr/bin/env bash
# Quick start: install what is missing, build, and mesh the bundled L-bracket with the default
# settings, then check the result independently.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
mkdir -p out
./build/hexembed mesh examples/lbracket.step -o out/lbracket.msh -o out/lbracket.exo -o out/lbracket.inp \
  -o out/lbracket.vtu --report out/lbracket.json
./build/hexembed check out/lbracket.msh --cad examples/lbracket.step --min-sj 0.2 --max-dist-cells 0.05 || true
echo "hexembed: wrote out/lbracket.{msh,exo,inp,vtu} (gmsh, Exodus II, Abaqus, ParaView); report in out/lbracket.json"
