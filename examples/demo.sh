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

# --- Maya ASCII (mayaio cat / check / stats / grep, mayaio.ascii) ---------------------------
say "Maya ASCII: round trip, check, stats, grep and an edit of examples/scene.ma"
mayaio cat scene.ma -o "$out/scene.ma"
cmp scene.ma "$out/scene.ma" && echo "mayaio cat: identical bytes ($(wc -c < scene.ma) bytes)"
mayaio check scene.ma prop.ma && echo "mayaio check: no problems in scene.ma and prop.ma"
mayaio stats scene.ma
mayaio grep scene.ma --command setAttr --attr .ftn
python - "$out/scene_retextured.ma" <<'PY'
import sys
from mayaio import ascii
doc = ascii.read("scene.ma")
ftn = next(s for s in doc.statements if s.command == "setAttr" and s.args[0].text == ".ftn")
doc.set_args(ftn.id, [".ftn", "/show/assets/wood_albedo_v2.exr"])
doc.write(sys.argv[1])
before, after = ascii.read("scene.ma").to_bytes(), open(sys.argv[1], "rb").read()
changed = sum(1 for a, b in zip(before.splitlines(), after.splitlines()) if a != b)
print(f"edited the texture path: {changed} line changed, written to {sys.argv[1]}")
PY
mayaio check "$out/scene_retextured.ma" && echo "mayaio check: the edited scene is clean"
