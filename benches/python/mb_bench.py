"""Maya binary scenes (issue 11): .mb scene load vs the .ma scene load of the same scene
saved by Maya as .ma (corpus/mb-pairs), mb -> ma conversion, and the memory each takes,
every figure from a fresh process (benches/src/bin/mb_probe.rs, release build). mb -> ma is
measured three ways: `to_ma` (the text held whole, in-process), "streamed" (`to_ma_into` a
writer that drops the bytes, in-process: what `mayaio convert` does) and the whole
`mayaio convert FILE OUT.ma` process (wall time of the process, best of the runs; memory:
its max RSS minus the max RSS of the same binary converting the smallest corpus .mb, over
the file size: the mapped file's pages count, as they do for the user). The .mb scene
is loaded straight from the chunks; "via .ma" is the same bytes through their .ma form (the
load before the direct loader, `parse_through_ma`), "+ .ma form" the direct load followed by
making the .ma form (what the first value query adds).

Usage: python benches/python/mb_bench.py [--runs 7] [--top 4] [--no-build] [--probe PATH]
       [--paired ROUNDS]
Files: the largest .mb of corpus/mb-pairs (with their .ma twins) and of corpus/mb-more
(no twins: .mb figures only). Memory: peak resident (VmHWM) minus the resident size
before the first run (process + file bytes already read), over the file size; after the `;`
the same without the built-in schema and type tables (a fixed cost per process, about 5 MB,
shown when the probe reports it). `--probe` runs another build of mb_probe (an older
commit's, for a before/after in the same conditions).
Then ma -> mb: the whole `mayaio convert X.ma X.mb` process on the pairs' .ma twins.
`--paired ROUNDS` measures only the .mb scene load against its twin's, in paired rounds
(the figure to trust on a noisy host; see `paired`).
Prints Markdown rows for BENCHMARKS.md.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SHARED = Path(os.environ.get("MAYAIO_SHARED", ROOT.parent / "shared"))
TARGET = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
PROBE = TARGET / "release" / "mb_probe"
PROBE_USED = PROBE
CLI = TARGET / "release" / "mayaio"
GNU_TIME = "/usr/bin/time"


def build() -> None:
    subprocess.run(
        [
            "cargo",
            "build",
            "--release",
            "-q",
            "-p",
            "mayaio-benches",
            "--bin",
            "mb_probe",
            "-p",
            "mayaio-cli",
            "--bin",
            "mayaio",
        ],
        cwd=ROOT,
        check=True,
    )


def probe(mode: str, path: Path, runs: int) -> dict | None:
    """The probe's figures; None for a mode an older probe (`--probe`) does not have."""
    cmd = [str(PROBE_USED), mode, str(path), str(runs)]
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0 and "unknown mode" in out.stderr:
        return None
    out.check_returncode()
    return json.loads(out.stdout)


def cli_convert(path: Path, runs: int, out_dir: Path, out: str = "out.ma") -> tuple[float, int]:
    """Best wall seconds of `mayaio convert path OUT` and its largest max RSS (bytes).

    The max RSS comes from GNU time wrapping the process (a child forked from this Python
    process would count the Python process's pages from before its exec); 0 without it.
    """
    cmd = [str(CLI), "convert", str(path), str(out_dir / out)]
    best, rss = float("inf"), 0
    for _ in range(max(1, runs)):
        t = time.perf_counter()
        code = subprocess.run(cmd, capture_output=True).returncode
        best = min(best, time.perf_counter() - t)
        if code not in (0, 1):
            raise SystemExit(f"mayaio convert {path}: exit {code}")
        if Path(GNU_TIME).is_file():
            r = subprocess.run([GNU_TIME, "-f", "%M", *cmd], capture_output=True, text=True)
            rss = max(rss, int(r.stderr.strip().splitlines()[-1]) * 1024)
    return best, rss


def smallest(folder: Path) -> Path:
    return min((p for p in folder.rglob("*.mb") if p.is_file()), key=lambda p: p.stat().st_size)


def mbs(r: dict) -> float:
    return r["bytes"] / r["best_s"] / 1e6


def growth(r: dict) -> float:
    return max(0, r["peak_rss"] - r["baseline_rss"]) / r["bytes"]


def mem(r: dict) -> str:
    """Growth over the file size, and without the built-in tables when known."""
    if "tables_rss" not in r:
        return f"{growth(r):.2f}x"
    own = max(0, r["peak_rss"] - r["baseline_rss"] - r["tables_rss"]) / r["bytes"]
    return f"{growth(r):.2f}x; {own:.2f}x"


def largest(folder: Path, n: int) -> list[Path]:
    files = [p for p in folder.rglob("*.mb") if p.is_file()]
    files.sort(key=lambda p: p.stat().st_size, reverse=True)
    return files[:n]


def paired(files: list[Path], rounds: int, runs: int) -> None:
    """The .mb scene load against the .ma load of its twin on a noisy host: each round is
    one probe process of the .mb then one of the twin, back to back (the same host state
    for both), each giving the best of its `runs` loads; reported are the median of the
    rounds' figures, their best, the ratio of the medians and in how many rounds the .mb
    was the faster (one pass per file cannot settle 15% on a host whose speed moves 1.5x
    between passes)."""
    print(f"paired rounds: {rounds} x ({runs} loads of the .mb, {runs} of the twin)")
    print("| pair | .mb MB/s median (best) | .ma twin MB/s median (best) | ratio | .mb faster in |")
    print("|---|---:|---:|---:|---:|")
    for mb in files:
        twin = mb.with_suffix(".ma")
        if not twin.is_file():
            continue
        a: list[float] = []
        b: list[float] = []
        for _ in range(rounds):
            for path, into in ((mb, a), (twin, b)):
                r = probe("scene", path, runs)
                if r is None:
                    print(f"| {mb.stem} | the probe has no scene mode | | | |")
                    return
                into.append(mbs(r))
        wins = sum(x > y for x, y in zip(a, b))
        ma, mt = statistics.median(a), statistics.median(b)
        print(
            f"| {mb.stem} | {ma:.0f} ({max(a):.0f}) | {mt:.0f} ({max(b):.0f}) "
            f"| {ma / mt:.2f}x | {wins} of {rounds} rounds |"
        )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=7)
    ap.add_argument("--top", type=int, default=4)
    ap.add_argument("--no-build", action="store_true")
    ap.add_argument("--probe", type=Path, help="another mb_probe binary (implies --no-build)")
    ap.add_argument("--cli", type=Path, help="another mayaio binary (implies --no-build)")
    ap.add_argument(
        "--paired",
        type=int,
        metavar="ROUNDS",
        help="only the .mb scene load against its twin's, in ROUNDS paired rounds",
    )
    args = ap.parse_args()
    global PROBE_USED, CLI
    if args.probe:
        PROBE_USED = args.probe
        args.no_build = True
    if args.cli:
        CLI = args.cli
        args.no_build = True
    if not (SHARED / "corpus").is_dir():
        print("mb_bench: no shared corpus, skipped")
        return
    if not args.no_build:
        build()
    print(f"load average before: {os.getloadavg()}")
    if args.paired:
        paired(largest(SHARED / "corpus/mb-pairs", args.top), args.paired, args.runs)
        print(f"load average after: {os.getloadavg()}")
        return
    out_dir = Path(tempfile.mkdtemp(prefix="mb_bench"))
    tiny = smallest(SHARED / "corpus")
    _, tiny_rss = cli_convert(tiny, args.runs, out_dir)
    print(f"`mayaio convert` memory baseline: {tiny.name} ({tiny.stat().st_size} bytes)")
    print(
        "| file | .mb bytes | mb parse MB/s | mb -> ma MB/s (mem) | streamed MB/s (mem) "
        "| `mayaio convert` MB/s (mem) | .mb scene MB/s (mem) "
        "| .mb scene via .ma MB/s (mem) | .mb scene + .ma form MB/s "
        "| .ma twin bytes | .ma scene MB/s (mem) |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    files = largest(SHARED / "corpus/mb-pairs", args.top)
    files += largest(SHARED / "corpus/mb-more", args.top)
    for mb in files:
        p = probe("parse", mb, args.runs)
        c = probe("convert", mb, args.runs)
        ci = probe("convert-into", mb, args.runs)
        streamed = "—" if ci is None else f"{mbs(ci):.1f} ({mem(ci)})"
        cli_s, cli_rss = cli_convert(mb, args.runs, out_dir)
        size = mb.stat().st_size
        cli = f"{size / cli_s / 1e6:.1f} ({max(0, cli_rss - tiny_rss) / size:.2f}x)"
        s = probe("scene", mb, args.runs)
        v = probe("scene-via-ma", mb, args.runs)
        f = probe("scene-then-ma", mb, args.runs)
        twin = mb.with_suffix(".ma")
        if twin.is_file():
            t = probe("scene", twin, args.runs)
            tw = f"{t['bytes']} | {mbs(t):.1f} ({mem(t)})"
        else:
            tw = "— | —"
        print(
            f"| {mb.relative_to(SHARED / 'corpus')} | {p['bytes']} | {mbs(p):.0f} "
            f"| {mbs(c):.1f} ({mem(c)}) | {streamed} | {cli} "
            f"| {mbs(s):.1f} ({mem(s)}) | {mbs(v):.1f} ({mem(v)}) "
            f"| {mbs(f):.1f} | {tw} |"
        )
    # ma -> mb (binary/write): the whole `mayaio convert X.ma OUT.mb` process on the pairs'
    # .ma twins, MB/s of .ma input (exit 1 is fine: something was listed as not written).
    print()
    print("| .ma twin | .ma bytes | `mayaio convert X.ma X.mb` MB/s (mem) | .mb bytes |")
    print("|---|---:|---:|---:|")
    for mb in largest(SHARED / "corpus/mb-pairs", args.top):
        ma = mb.with_suffix(".ma")
        if not ma.is_file():
            continue
        secs, rss = cli_convert(ma, args.runs, out_dir, "out.mb")
        size = ma.stat().st_size
        print(
            f"| {ma.relative_to(SHARED / 'corpus')} | {size} "
            f"| {size / secs / 1e6:.1f} ({max(0, rss - tiny_rss) / size:.2f}x) "
            f"| {(out_dir / 'out.mb').stat().st_size} |"
        )
    print(f"load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
