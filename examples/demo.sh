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

# --- anim: curves evaluated as Maya does, plotted; .mov channels -----------------------
say "Animation curves: bouncing_ball.anim (written by examples/generate_anim.py)"
mayaio anim info bouncing_ball.anim
say "Evaluated every 4 frames, in the file's units (frames in, cm and degrees out)"
mayaio anim eval bouncing_ball.anim ball.translateY ball.rotateZ --frames 1:49:4
mayaio anim plot bouncing_ball.anim -o "$out/bouncing_ball.png" --frames -5:60
echo "plot of the curves, keys and tangent handles: $out/bouncing_ball.png"
mayaio anim convert bouncing_ball.anim "$out/bouncing_ball.json"
mayaio mov export bouncing_ball.anim -o "$out/bouncing_ball.mov" --frames 1:48 \
  --channel-list "$out/bouncing_ball.channels"
mayaio mov info "$out/bouncing_ball.mov"
mayaio mov import "$out/bouncing_ball.mov" -o "$out/from_mov.anim" \
  --channels-file "$out/bouncing_ball.channels" --outputs linear,linear,angular,unitless
echo "keyed back from the .mov rows: $out/from_mov.anim"
