"""`mayaio clean` wall time (issue 12): every infected sample of the malware corpus, and a
big .mb with the worm inside Maya's own configuration script node, beside `mayaio audit` of
the same file in the same run (a clean is an audit, the edit, a re-parse and a re-audit).

Usage: .venv/bin/python benches/python/clean_bench.py [--runs 7] [--bin PATH] [--big FILE]
The native binary defaults to $CARGO_TARGET_DIR/release/mayaio (`cargo build --release -p
mayaio-cli`). The big .mb defaults to the corpus's largest, mb-pairs rig_example_02.mb
(2.4 MB); the worm is the `uifiguration` stage-one statement of the infected key.ma,
appended to the file's `uiConfigurationScriptNode.b` with mayaio's own .mb writer (the
fixture goes to a temporary folder). Runs alternate (audit, clean, audit, ...) so both see
the same load; medians are reported with the load average. `clean -o OUT` is timed: the
result is written, which is checked to be the original file again for the big .mb.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

import mayaio

ROOT = Path(__file__).resolve().parents[2]
SHARED = Path(os.environ.get("MAYAIO_SHARED", ROOT.parent / "shared"))
TARGET = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
KEY = "corpus/malware/infected/cpcgskill+VirusKiller_240429/testfiles/key.ma"
BIG = "corpus/mb-pairs/renaudll+omtk/omtk/examples/rig_example_02.mb"
UI = "uiConfigurationScriptNode"


def run(cmd: list[str]) -> float:
    """Wall seconds of one run."""
    t = time.perf_counter()
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
    return time.perf_counter() - t


def infect(src: Path, out: Path) -> None:
    """`src` with the worm appended to its UI configuration script, written to `out`."""
    worm = next(iter(mayaio.scene.read(SHARED / KEY).nodes(name="uifiguration")))["b"]
    scene = mayaio.scene.read(src)
    scene.set_attr(UI, "b", scene[UI]["b"] + worm, type="string")
    scene.write(out)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=7)
    ap.add_argument("--bin", default=str(TARGET / "release" / "mayaio"))
    ap.add_argument("--big", default=str(SHARED / BIG))
    a = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="mayaio-clean-bench-"))
    big = Path(a.big)
    fixture = tmp / f"infected-{big.name}"
    infect(big, fixture)
    files = sorted(
        p for p in (SHARED / "corpus/malware/infected").rglob("*") if p.suffix in (".ma", ".mb")
    )
    print(f"load average before: {os.getloadavg()[0]:.2f}")
    print("| file | bytes | audit s | clean -o s | clean MB/s |")
    print("|---|---:|---:|---:|---:|")
    total = {"audit": 0.0, "clean": 0.0, "bytes": 0}
    for f in [*files, fixture]:
        out = tmp / f"out{f.suffix}"
        audit_cmd = [a.bin, "audit", "--no-references", "--json", str(f)]
        clean_cmd = [a.bin, "clean", str(f), "-o", str(out)]
        ta, tc = [], []
        for _ in range(a.runs):
            ta.append(run(audit_cmd))
            out.unlink(missing_ok=True)
            tc.append(run(clean_cmd))
        ma, mc = statistics.median(ta), statistics.median(tc)
        size = f.stat().st_size
        if f is fixture:
            assert out.read_bytes() == big.read_bytes(), "the cleaned big .mb is not the original"
        else:
            total["audit"] += ma
            total["clean"] += mc
            total["bytes"] += size
        name = f.relative_to(SHARED) if f.is_relative_to(SHARED) else f"{big.name} + worm"
        print(f"| {name} | {size} | {ma:.4f} | {mc:.4f} | {size / mc / 1e6:.1f} |")
    print(
        f"| malware corpus ({len(files)} files) | {total['bytes']} | {total['audit']:.4f} "
        f"| {total['clean']:.4f} | {total['bytes'] / total['clean'] / 1e6:.1f} |"
    )
    print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
