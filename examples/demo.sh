#!/usr/bin/env bash
# Runs mayaio on the bundled examples and prints what it found (called by `make demo`).
set -euo pipefail
cd "$(dirname "$0")"
out="${DEMO_OUT:-../demo-out}"
mkdir -p "$out"
say() { printf '\n\033[1m== %s\033[0m\n' "$*"; }

# --- Maya ASCII (mayaio cat / check / stats / grep, mayaio.ascii) ---------------------------
say "Maya ASCII: round trip, check, stats, grep and an edit of examples/ascii/scene.ma"
mayaio cat ascii/scene.ma -o "$out/scene.ma"
cmp ascii/scene.ma "$out/scene.ma" && echo "mayaio cat: identical bytes ($(wc -c < ascii/scene.ma) bytes)"
mayaio check ascii/scene.ma ascii/prop.ma && echo "mayaio check: no problems in scene.ma and prop.ma"
mayaio stats ascii/scene.ma
mayaio grep ascii/scene.ma --command setAttr --attr .ftn
python - "$out/scene_retextured.ma" <<'PY'
import sys
from mayaio import ascii
doc = ascii.read("ascii/scene.ma")
ftn = next(s for s in doc.statements if s.command == "setAttr" and s.args[0].text == ".ftn")
doc.set_args(ftn.id, [".ftn", "/show/assets/wood_albedo_v2.exr"])
doc.write(sys.argv[1])
before, after = ascii.read("ascii/scene.ma").to_bytes(), open(sys.argv[1], "rb").read()
changed = sum(1 for a, b in zip(before.splitlines(), after.splitlines()) if a != b)
print(f"edited the texture path: {changed} line changed, written to {sys.argv[1]}")
PY
mayaio check "$out/scene_retextured.ma" && echo "mayaio check: the edited scene is clean"
