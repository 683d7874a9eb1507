#!/usr/bin/env bash
# Runs mayaio on the bundled examples and prints what it found (called by `make demo`).
set -euo pipefail
cd "$(dirname "$0")"
out="${DEMO_OUT:-../demo-out}"
mkdir -p "$out"
say() { printf '\n\033[1m== %s\033[0m\n' "$*"; }
