#!/usr/bin/env bash
# Runs mayaio on the bundled examples and prints what it found (called by `make demo`).
set -euo pipefail
cd "$(dirname "$0")"
out="${DEMO_OUT:-../demo-out}"
mkdir -p "$out"
say() { printf '\n\033[1m== %s\033[0m\n' "$*"; }

say "Maya IFF images: a render mayaio wrote (examples/render.iff), inspected like iffInfo"
mayaio image info render.iff
say "One pixel, counted from the top-left (the file stores rows bottom-up), like iffPixel"
mayaio image pixel render.iff 84 75
say "A preview of colour, alpha and Z side by side (like fcheck)"
mayaio image view render.iff -o "$out/render.preview.png"
say "Converting like imgcvt: PNG (+ a depth picture), EXR with a Z channel, and back"
mayaio convert render.iff "$out/render.png" --depth-to "$out/render-depth.png"
mayaio convert render.iff "$out/render.exr"
mayaio convert "$out/render.exr" "$out/render-from-exr.iff" --bits 8
python - "$out" <<'PY'
import sys

import numpy as np

import mayaio.image as mi

out = sys.argv[1]
a, b = mi.read("render.iff"), mi.read(f"{out}/render-from-exr.iff")
print(f"numpy: pixels {a.pixels.shape} {a.pixels.dtype}, depth {a.depth.shape} {a.depth.dtype}")
same = np.array_equal(a.pixels, b.pixels) and np.array_equal(a.depth, b.depth)
print(f"IFF -> EXR -> IFF keeps every sample and Z value: {same}")
d = a.distance()
print(f"nearest surface {np.nanmin(d):.2f}, farthest {np.nanmax(d):.2f} (distance = -1/Z)")
PY
ls -l "$out"/render*
