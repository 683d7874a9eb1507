"""Python ``mayaio.read`` of the scene model against the Rust load of the same bytes, in
one run: the shared corpus (concatenated, as the criterion ``scene`` bench loads it, and
file by file) and a big generated scene. Prints a Markdown table with the ratio
Python / Rust (the issue's target: <= 1.3).

The Rust figures come from the criterion ``scene`` bench (``scene_corpus/mayaio_scene_load``
and ``scene_big/mayaio_scene_read_mmap``[``_threads``]), run here with a short
measurement time; the Python extension should be a release build (``make bench`` does
``maturin develop --release``).

Usage: python benches/python/scene_python_vs_rust.py [--input FILE] [--size-mb N]
       [--runs 3] [--measurement-time 5] [--no-rust]
The big scene is --input, else $MAYAIO_BENCH_DATA/big1000.ma, else one of --size-mb made
by ../shared/tools/gen_bigma.py into $MAYAIO_BENCH_DATA.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Callable

import mayaio
from mayaio import scene as mscene

ROOT = Path(__file__).resolve().parents[2]
SHARED = Path(os.environ.get("MAYAIO_SHARED", ROOT.parent / "shared"))
DATA = Path(os.environ.get("MAYAIO_BENCH_DATA", ROOT.parent / "bench-data"))
UNITS = {"ns": 1e-9, "µs": 1e-6, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def best(f: Callable[[], object], runs: int) -> float:
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def big_input(a: argparse.Namespace) -> Path | None:
    if a.input:
        return Path(a.input)
    default = DATA / "big1000.ma"
    if default.exists() and a.size_mb is None:
        return default
    size = a.size_mb or 100
    out = DATA / f"big{size}.ma"
    if not out.exists():
        gen = SHARED / "tools" / "gen_bigma.py"
        if not gen.exists():
            return None
        DATA.mkdir(parents=True, exist_ok=True)
        subprocess.run(
            [sys.executable, str(gen), "--target-mb", str(size), "--out", str(out)], check=True
        )
    return out


def criterion(big: Path | None, measurement: float, corpus: bool) -> dict[str, float]:
    """Seconds per iteration (criterion's estimate) of the Rust scene loads."""
    names = []
    if corpus:
        names.append("scene_corpus/mayaio_scene_load$")
    if big is not None:
        names += ["scene_big/mayaio_scene_read_mmap$", "scene_big/mayaio_scene_read_mmap_threads$"]
    env = dict(os.environ)
    with tempfile.TemporaryDirectory() as tmp:
        if big is not None:
            # The bench reads $MAYAIO_BENCH_DATA/big1000.ma: point that name at the input.
            (Path(tmp) / "big1000.ma").symlink_to(big.resolve())
            env["MAYAIO_BENCH_DATA"] = tmp
        env["MAYAIO_SHARED"] = str(SHARED)
        cmd = ["cargo", "bench", "-q", "-p", "mayaio-benches", "--bench", "scene", "--"]
        cmd += ["|".join(names), "--warm-up-time", "1", "--measurement-time", str(measurement)]
        cmd += ["--noplot"]
        r = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(r.stderr[-2000:])
    found = {}
    pattern = r"(scene_\w+/\w+)\s+time:\s+\[\S+ \S+ ([\d.]+) (\S+) \S+ \S+\]"
    for m in re.finditer(pattern, r.stdout):
        found[m.group(1)] = float(m.group(2)) * UNITS[m.group(3)]
    return found


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--input", help="the big scene (default: big1000.ma in bench-data)")
    ap.add_argument("--size-mb", type=int, help="generate a big scene of this size instead")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--measurement-time", type=float, default=5.0)
    ap.add_argument("--no-rust", action="store_true", help="Python figures only")
    a = ap.parse_args()

    corpus = sorted((SHARED / "corpus" / "ma").rglob("*.ma"))
    rows: list[tuple[str, float, str]] = []
    if corpus:
        data = b"".join(p.read_bytes() for p in corpus)
        t = best(lambda: len(mscene.parse(data, threads=1)), a.runs)
        rows.append(("corpus concatenated, parse, 1 thread", t, "scene_corpus/mayaio_scene_load"))
        t = best(lambda: [len(mayaio.read(p)) for p in corpus], a.runs)
        rows.append((f"corpus, mayaio.read of {len(corpus)} files", t, ""))
    big = big_input(a)
    if big is not None and big.exists():
        mb = big.stat().st_size / 1e6
        subprocess.run(["cat", str(big)], stdout=subprocess.DEVNULL, check=True)  # page cache
        t = best(lambda: len(mscene.read(big, threads=1)), a.runs)
        rows.append((f"{big.name} ({mb:.0f} MB), 1 thread", t, "scene_big/mayaio_scene_read_mmap"))
        t = best(lambda: len(mayaio.read(big)), a.runs)
        label = f"{big.name} ({mb:.0f} MB), all threads"
        rows.append((label, t, "scene_big/mayaio_scene_read_mmap_threads"))
    rust = {} if a.no_rust else criterion(big, a.measurement_time, bool(corpus))

    print(f"mayaio {mayaio.__version__}, Python {sys.version.split()[0]}, {os.cpu_count()} cores")
    print()
    print("| input | Python mayaio.read | Rust Scene load | ratio (target <= 1.3) |")
    print("|---|---:|---:|---:|")
    for label, t, key in rows:
        r = rust.get(key)
        if r:
            print(f"| {label} | {t * 1e3:.1f} ms | {r * 1e3:.1f} ms | {t / r:.2f}x |")
        else:
            print(f"| {label} | {t * 1e3:.1f} ms | - | - |")


if __name__ == "__main__":
    main()
