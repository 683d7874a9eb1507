"""System-level Maya ASCII figures on the ~1 GB benchmark scene, in one run, next to the
same file's `wc -l` and `cp`: scan speed, streaming and whole-document peak memory, write
speed, parallel speed-up. Prints a Markdown table (BENCHMARKS.md) and writes JSON.

Usage: python benches/python/ascii_system.py [--runs 3] [FILE]
The file defaults to $MAYAIO_BENCH_DATA/big1000.ma (made by the criterion bench, or by
../shared/tools/gen_bigma.py --target-mb 1000). Run on a quiet machine.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DATA = Path(os.environ.get("MAYAIO_BENCH_DATA", ROOT.parent / "bench-data"))
TARGET = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))


def probe() -> Path:
    subprocess.run(
        ["cargo", "build", "--release", "-q", "-p", "mayaio-benches", "--bin", "ascii_probe"],
        cwd=ROOT,
        check=True,
    )
    return TARGET / "release" / "ascii_probe"


def timed(cmd: list[str], part: int | None) -> tuple[float, int]:
    """Seconds and peak RSS (KiB) of one run. `part` picks the probe's own timing of its
    read (0), of what follows the read (1), or of both (2); None is the process's wall
    time (for wc and cp), from /usr/bin/time -v."""
    r = subprocess.run(["/usr/bin/time", "-v", *cmd], capture_output=True, text=True, check=True)
    wall = re.search(r"Elapsed \(wall clock\) time.*: (?:(\d+):)?(\d+):([\d.]+)", r.stderr)
    rss = re.search(r"Maximum resident set size \(kbytes\): (\d+)", r.stderr)
    if not wall or not rss:
        raise RuntimeError(r.stderr)
    if part is None:
        h, m, s = wall.groups()
        seconds = int(h or 0) * 3600 + int(m) * 60 + float(s)
    else:
        read, op = (float(x) for x in r.stdout.split()[:2])
        seconds = (read, op, read + op)[part]
    return seconds, int(rss.group(1))


def best(cmd: list[str], runs: int, part: int | None = None) -> tuple[float, int]:
    results = [timed(cmd, part) for _ in range(runs)]
    return min(r[0] for r in results), max(r[1] for r in results)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("file", nargs="?", default=str(DATA / "big1000.ma"))
    ap.add_argument("--runs", type=int, default=3)
    a = ap.parse_args()
    src = Path(a.file)
    if not src.exists():
        print(f"skipping: {src} does not exist (run `make bench` once, or gen_bigma.py)")
        return
    exe = str(probe())
    size = src.stat().st_size
    out = src.with_name("ascii_system_copy.ma")
    subprocess.run(["cat", str(src)], stdout=subprocess.DEVNULL, check=True)  # page cache
    rows: dict[str, tuple[float, int]] = {}
    rows["wc -l"] = best(["wc", "-l", str(src)], a.runs)
    rows["cp"] = best(["cp", str(src), str(out)], a.runs)
    rows["cp + fsync"] = best(["sh", "-c", f'cp "{src}" "{out}" && sync "{out}"'], a.runs)
    rows["mayaio scan (read), 1 thread"] = best([exe, "scan", str(src), "1"], a.runs, 0)
    rows["mayaio scan (read), 2 threads"] = best([exe, "scan", str(src), "2"], a.runs, 0)
    rows["mayaio stream"] = best([exe, "stream", str(src)], a.runs, 0)
    rows["mayaio write unchanged"] = best([exe, "write-plain", str(src), str(out)], a.runs, 1)
    atomic = [exe, "write", str(src), str(out)]
    rows["mayaio write unchanged, atomic + fsync"] = best(atomic, a.runs, 1)
    rows["mayaio read + parse every statement"] = best([exe, "parse", str(src)], a.runs, 2)
    out.unlink(missing_ok=True)

    mb = size / 1e6
    print(f"\nfile: {src} ({size} bytes), best of {a.runs} runs, page cache warm\n")
    print("| operation | seconds | MB/s | peak RSS (MiB) |")
    print("|---|---:|---:|---:|")
    for name, (sec, rss) in rows.items():
        print(f"| {name} | {sec:.2f} | {mb / sec:,.0f} | {rss / 1024:,.0f} |")
    wc, cp = rows["wc -l"][0], rows["cp"][0]
    scan1 = rows["mayaio scan (read), 1 thread"][0]
    scan2 = rows["mayaio scan (read), 2 threads"][0]
    ratios = {
        "scan speed / wc -l speed": wc / scan1,
        "stream speed / wc -l speed": wc / rows["mayaio stream"][0],
        "unchanged write speed / cp speed": cp / rows["mayaio write unchanged"][0],
        "atomic write speed / (cp + fsync) speed": rows["cp + fsync"][0]
        / rows["mayaio write unchanged, atomic + fsync"][0],
        "parallel speed-up, 2 threads": scan1 / scan2,
        "stream peak RSS (MiB)": rows["mayaio stream"][1] / 1024,
        "whole-document peak RSS / file size": rows["mayaio scan (read), 1 thread"][1]
        * 1024
        / size,
        "whole-document peak RSS / file size, 2 threads": rows["mayaio scan (read), 2 threads"][1]
        * 1024
        / size,
    }
    print("\n| ratio | value |\n|---|---:|")
    for k, v in ratios.items():
        print(f"| {k} | {v:.2f} |")
    report = DATA / "ascii_system.json"
    report.write_text(
        json.dumps({"file": str(src), "bytes": size, "rows": rows, "ratios": ratios}, indent=1)
    )
    print(f"\nwrote {report}", file=sys.stderr)


if __name__ == "__main__":
    main()
