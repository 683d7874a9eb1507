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

# --- Scenes (mayaio info / tree / get / set / connections / refs / to-json) ------------------
say "Scene summary of examples/scene.ma (script nodes listed, never run)"
mayaio info scene.ma
say "The DAG, and the referenced prop.ma read: its nodes under their namespace"
mayaio tree scene.ma
mayaio ls scene.ma --references all --name "prop:*" --long --show-type
say "Typed values: box.translate (file units) and the texture path"
mayaio get scene.ma box.translate
mayaio get scene.ma wood.fileTextureName
say "What feeds the shading group, followed all the way up"
mayaio connections scene.ma woodSG --upstream --depth 0
mayaio refs scene.ma --recursive --all
say "An edit: move the box up; one line changes, every other byte stays"
mayaio set scene.ma box.translate 0 2 0 -o "$out/scene_moved.ma"
diff scene.ma "$out/scene_moved.ma" || true
mayaio to-json scene.ma -o "$out/scene.json"
echo "the whole scene as JSON: $out/scene.json ($(wc -c < "$out/scene.json") bytes)"

# --- deps and repath -------------------------------------------------------------------------
say "Every file scene.ma needs (exit 1: something is missing), and a Deadline Cloud asset_references.yaml"
mayaio deps scene.ma --asset-references "$out/asset_references.yaml" || true
cat "$out/asset_references.yaml"
say "Repath: what a Windows farm would read (report only), then written with a log"
mayaio repath scene.ma --map "sourceimages=//server/textures" --map "prop.ma=P:/assets/prop.ma"
mayaio repath scene.ma --map "sourceimages=//server/textures" -o "$out/scene_farm.ma" \
  --log "$out/repath.jsonl"
diff scene.ma "$out/scene_farm.ma" || true
echo "changes logged with sha256 before/after: $out/repath.jsonl"

# --- .ma -> .mb: the example prop written as a Maya binary scene -----------------------------
say "mayaio convert prop.ma prop.mb: a 64-bit Maya binary scene; what it cannot carry yet is listed (exit 1)"
mayaio convert prop.ma "$out/prop.mb" || echo "exit status $? (1: something was not written, listed above)"
mayaio iff check -v "$out/prop.mb"
mayaio get "$out/prop.mb" crate.translate
mayaio convert "$out/prop.mb" "$out/prop_from_mb.ma" || true

# --- diff, textconv, requires: scene review and plug-in surgery --------------------------
say "Semantic diff of the moved box against the original (exit 1: different)"
mayaio diff scene.ma "$out/scene_moved.ma" || test $? -eq 1
say "git textconv lines around the edit (git diff with: *.ma diff=maya + diff.maya.textconv)"
mayaio textconv scene.ma > "$out/scene.textconv"
mayaio textconv "$out/scene_moved.ma" > "$out/scene_moved.textconv"
diff "$out/scene.textconv" "$out/scene_moved.textconv" || true
say "Plug-in requirements: a copy of scene.ma that requires an unused plug-in"
sed 's/^requires maya "2024";$/requires maya "2024";\nrequires "stereoCamera" "10.0";/' scene.ma \
  > "$out/scene_plugin.ma"
mayaio requires "$out/scene_plugin.ma"
mayaio requires "$out/scene_plugin.ma" --remove stereoCamera -o "$out/scene_noplugin.ma"
mayaio diff scene.ma "$out/scene_noplugin.ma" && echo "after the removal: the same scene as scene.ma"

# --- view: fcheck in the browser --------------------------------------------------------------
say "mayaio view: the viewer page written as static files (a live server would be: mayaio view render.iff)"
mayaio view --static "$out/view" render.iff scene.ma bouncing_ball.anim
echo "open $out/view/index.html in a browser: channels, probe, header; the outliner; the curves"

# --- audit / clean: scene security, nothing run --------------------------------------------------
say "mayaio audit: a scene written here with an autorun script node that carries the Vaccine family's marker names (harmless code)"
cat > "$out/suspect.ma" <<'MA'
//Maya ASCII 2022 scene
requires maya "2022";
createNode transform -n "box";
createNode script -n "rig:vaccine_gene";
	setAttr ".b" -type "string" "# mayaio demo: the family's marker names only, no payload\npetri_dish_path = None\npetri_dish_gene = []";
	setAttr ".st" 1;
	setAttr ".stp" 1;
MA
mayaio audit "$out/suspect.ma" || echo "exit status $? (3: infected)"
say "mayaio clean: the family's node removed (written to a new file), the result audited again"
mayaio clean "$out/suspect.ma" -o "$out/suspect_clean.ma"
mayaio audit "$out/suspect_clean.ma"
