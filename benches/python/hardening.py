"""Figures of the hardening work (issue 17): the read strategy on the 1 GB scene, and time
and peak memory of the hostile big cases, each in a fresh process under /usr/bin/time.

Usage: python benches/python/hardening.py [--runs 3] [--old-probe PATH] [FILE]
FILE defaults to $MAYAIO_BENCH_DATA/big1000.ma (gen_bigma.py --target-mb 1000).
--old-probe: an ascii_probe built before the guarded maps, for the old figure.
Prints Markdown rows for BENCHMARKS.md.
"""

from __future__ import annotations

import argparse
import gzip
import os
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DATA = Path(os.environ.get("MAYAIO_BENCH_DATA", ROOT.parent / "bench-data"))
TARGET = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))


def build() -> tuple[Path, Path]:
    for pkg, binary in (("mayaio-benches", "ascii_probe"), ("mayaio-cli", "mayaio")):
        subprocess.run(
            ["cargo", "build", "--release", "-q", "-p", pkg, "--bin", binary], cwd=ROOT, check=True
        )
    return TARGET / "release" / "ascii_probe", TARGET / "release" / "mayaio"


def timed(cmd: list[str], env: dict[str, str] | None = None) -> tuple[float, int, int, str]:
    """Wall seconds, peak RSS (KiB), exit code and stdout of one run."""
    r = subprocess.run(
        ["/usr/bin/time", "-v", *cmd],
        capture_output=True,
        text=True,
        env={**os.environ, **(env or {})},
    )
    wall = re.search(r"Elapsed \(wall clock\) time.*: (?:(\d+):)?(\d+):([\d.]+)", r.stderr)
    rss = re.search(r"Maximum resident set size \(kbytes\): (\d+)", r.stderr)
    code = re.search(r"Exit status: (\d+)", r.stderr)
    if not wall or not rss:
        raise RuntimeError(r.stderr)
    h, m, s = wall.groups()
    return (
        int(h or 0) * 3600 + int(m) * 60 + float(s),
        int(rss.group(1)),
        int(code.group(1)) if code else -1,
        r.stdout,
    )


def probe_best(cmd: list[str], runs: int, env: dict[str, str] | None = None) -> tuple[float, int]:
    """Best read time reported by ascii_probe itself, and the largest peak RSS."""
    times, peaks = [], []
    for _ in range(runs):
        _, rss, _, out = timed(cmd, env)
        times.append(float(out.split()[0]))
        peaks.append(rss)
    return min(times), max(peaks)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("file", nargs="?", default=str(DATA / "big1000.ma"))
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--old-probe")
    a = ap.parse_args()
    probe, cli = build()
    big = Path(a.file)
    print("| case | seconds | peak RSS | exit |")
    print("|---|---:|---:|---:|")
    if big.exists():
        subprocess.run(["cat", str(big)], stdout=subprocess.DEVNULL, check=True)
        rows = []
        if a.old_probe:
            rows.append(("old: unguarded mmap (before this change)", [a.old_probe], None))
        rows.append(("new: guarded mmap (default)", [str(probe)], None))
        rows.append(
            ("read() into memory (mmap_threshold = MAX)", [str(probe)], {"PROBE_READ": "1"})
        )
        for label, exe, env in rows:
            for threads in ("1", "2"):
                s, rss = probe_best([*exe, "scan", str(big), threads], a.runs, env)
                print(
                    f"| scan 1 GB, {threads} thread(s), {label} | {s:.2f} | {rss >> 10} MiB | 0 |"
                )
    with tempfile.TemporaryDirectory() as tmp:
        t = Path(tmp)
        head = b'//Maya ASCII 2024 scene\nrequires maya "2024";\ncreateNode mesh -n "m";\n'
        one = t / "one_setattr_50mb.ma"
        with open(one, "wb") as f:
            f.write(head + b'\tsetAttr ".vt[0:8388607]"')
            f.write(b" 0.5" * (12_500_000))
            f.write(b";\n")
        bomb = t / "bomb.ma.gz"
        with gzip.open(bomb, "wb", compresslevel=9) as f:
            f.write(head)
            block = b"\t" * (1 << 20)
            for _ in range(2048):
                f.write(block)
        cases = [
            ("check of one 50 MB setAttr", [str(cli), "check", str(one)]),
            (
                f"info of a {bomb.stat().st_size >> 10} KiB .ma.gz of 2 GiB (ratio cap)",
                [str(cli), "info", str(bomb)],
            ),
            ("cat of the same bomb -o x.ma", [str(cli), "cat", str(bomb), "-o", str(t / "x.ma")]),
            ("info /dev/zero (default 4 GiB cap)", [str(cli), "info", "/dev/zero"]),
            (
                "check /dev/zero --max-inflate 256M",
                [str(cli), "--max-inflate", "256M", "check", "/dev/zero"],
            ),
        ]
        for label, cmd in cases:
            s, rss, code, _ = timed(cmd)
            print(f"| {label} | {s:.2f} | {rss >> 10} MiB | {code} |")
        assert not any(n.startswith(".mayaio-") for n in os.listdir(t))
    if shutil.which("nproc"):
        print(
            f"\n(nproc {subprocess.run(['nproc'], capture_output=True, text=True).stdout.strip()})"
        )


if __name__ == "__main__":
    main()
