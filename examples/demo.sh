#!/usr/bin/env bash
# Runs mayaio on the bundled examples and prints what it found (called by `make demo`).
set -euo pipefail
cd "$(dirname "$0")"
out="${DEMO_OUT:-../demo-out}"
mkdir -p "$out"
say() { printf '\n\033[1m== %s\033[0m\n' "$*"; }

say "Generic IFF: the structure of a flib file mayaio wrote (examples/particles.iff)"
mayaio iff tree --preview particles.iff
say "iff check (quiet on success; -v says OK)"
mayaio iff check -v particles.iff
say "The PROP-shared channel name, dumped with iff cat"
mayaio iff cat particles.iff --chunk DEMO/FRAM/FRAM/CHNM; echo
