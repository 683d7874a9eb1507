"""`mayaio batch check` and `batch audit` at farm scale: 10,000 small scenes and 1 GB of big ones.

Builds two trees outside the repository (``--dir``, default ``/tmp/mayaio-batch-bench``):
``small/``, 10,000 copies of the shared corpus's small .ma files in 100 directories, and
``big/``, copies of a scene from ``gen_bigma.py`` adding up to 1 GB. Then, in one run:

* ``mayaio batch check TREE -j 1`` and ``-j 2`` (records to a file): wall time, files/s,
  MB/s, the speed-up of two workers, and the peak memory of the whole process tree
  (supervisor + workers, resident set sampled every 10 ms);
* the same files through plain ``mayaio check --json`` in one process on one thread
  (``RAYON_NUM_THREADS=1``), the yardstick for the per-file overhead of the batch:
  (batch -j 1 wall - plain wall) / files;
* beside the wall time, the CPU time (user + system, of the whole process tree) per GB: the
  figure that still means something on a loaded machine.

Usage: ``python benches/python/batch_scale.py [--mayaio PATH] [--dir DIR] [--runs 3]``
(best of the runs is reported).
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import subprocess
import sys
import threading
import time
from pathlib import Path

SHARED = Path(os.environ.get("MAYAIO_SHARED", Path(__file__).resolve().parents[3] / "shared"))


def make_small(root: Path, count: int) -> Path:
    tree = root / "small"
    if tree.exists() and sum(1 for _ in tree.rglob("*.ma")) == count:
        return tree
    shutil.rmtree(tree, ignore_errors=True)
    src = sorted(
        (p for p in (SHARED / "corpus" / "ma").rglob("*.ma") if p.stat().st_size < 64 << 10),
        key=lambda p: str(p),
    )
    for i in range(count):
        d = tree / f"d{i % 100:03d}"
        d.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(src[i % len(src)], d / f"s{i:05d}.ma")
    return tree


def make_big(root: Path, total_mb: int, each_mb: int) -> Path:
    tree = root / "big"
    want = total_mb // each_mb
    if tree.exists() and len(list(tree.glob("*.ma"))) == want:
        return tree
    shutil.rmtree(tree, ignore_errors=True)
    tree.mkdir(parents=True)
    first = tree / "big00.ma"
    subprocess.run(
        [
            sys.executable,
            str(SHARED / "tools" / "gen_bigma.py"),
            "--target-mb",
            str(each_mb),
            "--out",
            str(first),
        ],
        check=True,
    )
    for i in range(1, want):
        shutil.copyfile(first, tree / f"big{i:02d}.ma")
    return tree


def tree_rss(pid: int) -> int:
    """Resident bytes of a process and its descendants (Linux /proc)."""
    total = 0
    stack = [pid]
    while stack:
        p = stack.pop()
        try:
            with open(f"/proc/{p}/statm") as f:
                total += int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
            for t in os.listdir(f"/proc/{p}/task"):
                with open(f"/proc/{p}/task/{t}/children") as f:
                    stack.extend(int(c) for c in f.read().split())
        except (OSError, ValueError):
            continue
    return total


def children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def timed(cmd: list[str], env: dict | None = None) -> tuple[float, int, float]:
    """Wall seconds, peak tree RSS and CPU seconds (user + system) of a command."""
    cpu0 = children_cpu()
    start = time.perf_counter()
    proc = subprocess.Popen(
        cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env={**os.environ, **(env or {})}
    )
    peak = 0
    done = threading.Event()

    def sample() -> None:
        nonlocal peak
        while not done.is_set():
            peak = max(peak, tree_rss(proc.pid))
            time.sleep(0.01)

    t = threading.Thread(target=sample)
    t.start()
    proc.wait()
    wall = time.perf_counter() - start
    done.set()
    t.join()
    return wall, peak, children_cpu() - cpu0


def best(runs: int, cmd: list[str], env: dict | None = None) -> tuple[float, int, float]:
    results = [timed(cmd, env) for _ in range(runs)]
    return (
        min(r[0] for r in results),
        max(r[1] for r in results),
        min(r[2] for r in results),
    )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--mayaio", default=shutil.which("mayaio") or "mayaio")
    ap.add_argument("--dir", default="/tmp/mayaio-batch-bench")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--small", type=int, default=10_000)
    ap.add_argument("--big-mb", type=int, default=1000)
    ap.add_argument("--each-mb", type=int, default=100)
    ap.add_argument(
        "--commands", default="check,audit", help="comma-separated per-file commands to time"
    )
    a = ap.parse_args()
    root = Path(a.dir)
    trees = {"small": make_small(root, a.small), "big": make_big(root, a.big_mb, a.each_mb)}
    out = root / "out.jsonl"
    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    print(f"mayaio: {a.mayaio}; {os.cpu_count()} cores; best of {a.runs}; load average {load}")
    print(
        "| command | tree | files | MB | run | wall s | files/s | MB/s | peak RSS MiB | CPU s/GB |"
    )
    print("|---|---|---:|---:|---|---:|---:|---:|---:|---:|")
    for command in a.commands.split(","):
        for name, tree in trees.items():
            paths = sorted(str(p) for p in tree.rglob("*.ma"))
            mb = sum(os.path.getsize(p) for p in paths) / 1e6
            rows = {}
            batch = [a.mayaio, "batch", command, str(tree), "--jsonl", str(out), "-q"]
            for label, cmd, env in [
                (
                    f"plain `mayaio {command}`, 1 thread",
                    [a.mayaio, command, "--json", *paths],
                    {"RAYON_NUM_THREADS": "1"},
                ),
                ("batch -j 1", [*batch, "-j", "1"], None),
                ("batch -j 2", [*batch, "-j", "2"], None),
            ]:
                wall, peak, cpu = best(a.runs, cmd, env)
                rows[label] = wall
                print(
                    f"| {command} | {name} | {len(paths)} | {mb:.0f} | {label} | {wall:.2f} | "
                    f"{len(paths) / wall:.0f} | {mb / wall:.0f} | {peak / 2**20:.0f} | "
                    f"{cpu / (mb / 1e3):.2f} |"
                )
            speedup = rows["batch -j 1"] / rows["batch -j 2"]
            plain = rows[f"plain `mayaio {command}`, 1 thread"]
            overhead = (rows["batch -j 1"] - plain) / len(paths)
            print(
                f"| {command} | {name} | | | -j 2 speed-up {speedup:.2f}x; per-file overhead "
                f"of batch {overhead * 1e3:.3f} ms | | | | | |"
            )


if __name__ == "__main__":
    main()
