"""`mayaio batch check` and `batch audit` at farm scale: 10,000 small scenes and 1 GB of big ones.

Builds two trees outside the repository (``--dir``, default ``/tmp/mayaio-batch-bench``):
``small/``, 10,000 copies of the shared corpus's small .ma files in 100 directories, and
``big/``, copies of a scene from ``gen_bigma.py`` adding up to 1 GB. Then, in one run:

* ``mayaio batch check TREE -j 1`` and ``-j 2`` (records to a file), interleaved (j1, j2,
  j1, j2 ...) so that both see the same machine: best and median wall time, CPU time (user
  + system of the whole process tree, ``getrusage`` of the children), the load average
  before each run, and the speed-up of two workers both as the ratio of the best walls
  and as the median of the paired ratios (run i of -j 1 over run i of -j 2). CPU of -j 2
  over -j 1 above 1.0 is work the second worker adds (contention), below the wall ratio
  the machine's other load;
* the same files through plain ``mayaio check --json`` in one process on one thread
  (``RAYON_NUM_THREADS=1``), the yardstick for the per-file overhead of the batch:
  (best batch -j 1 wall - best plain wall) / files;
* the peak memory of the whole process tree (supervisor + workers, resident set sampled
  every 10 ms) in one untimed warm-up run of each configuration (the sampler would
  otherwise take CPU from the timed runs).

With ``--peer OLD`` (another build of ``mayaio``, e.g. the one before a change) its
``batch -j 1`` and ``-j 2`` run in the same rounds, interleaved with this build's, and the
summary gives the CPU of this build over the peer's: a comparison that the machine's other
load affects far less than two separate runs.

Usage: ``python benches/python/batch_scale.py [--mayaio PATH] [--peer OLD] [--dir DIR]
[--runs 7] [--quick] [--commands check,audit] [--trees small,big]``; ``--quick`` (5 rounds,
the plain peer 3 times) takes under 8 minutes on the 2-core VM (about 12 with ``--peer``).
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import statistics
import subprocess
import sys
import threading
import time
from dataclasses import dataclass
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


@dataclass
class Run:
    wall: float
    cpu: float
    load: float  # 1-minute load average just before the run
    peak: int = 0


def timed(cmd: list[str], env: dict | None = None, sample: bool = False) -> Run:
    """One run: wall seconds, CPU seconds (user + system of the whole process tree), the
    load average before it, and (``sample``) the peak resident memory of the tree."""
    load = os.getloadavg()[0]
    cpu0 = children_cpu()
    start = time.perf_counter()
    proc = subprocess.Popen(
        cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env={**os.environ, **(env or {})}
    )
    peak = 0
    done = threading.Event()

    def sampler() -> None:
        nonlocal peak
        while not done.is_set():
            peak = max(peak, tree_rss(proc.pid))
            time.sleep(0.01)

    t = threading.Thread(target=sampler) if sample else None
    if t:
        t.start()
    proc.wait()
    wall = time.perf_counter() - start
    done.set()
    if t:
        t.join()
    return Run(wall, children_cpu() - cpu0, load, peak)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    ap.add_argument("--mayaio", default=shutil.which("mayaio") or "mayaio")
    ap.add_argument("--peer", help="another mayaio build timed in the same rounds (batch only)")
    ap.add_argument("--dir", default="/tmp/mayaio-batch-bench")
    ap.add_argument("--runs", type=int, default=7, help="timed rounds (at least 5)")
    ap.add_argument(
        "--quick", action="store_true", help="5 rounds, the plain peer 3 times: under 8 minutes"
    )
    ap.add_argument("--small", type=int, default=10_000)
    ap.add_argument("--big-mb", type=int, default=1000)
    ap.add_argument("--each-mb", type=int, default=100)
    ap.add_argument(
        "--commands", default="check,audit", help="comma-separated per-file commands to time"
    )
    ap.add_argument("--trees", default="small,big", help="comma-separated: small, big")
    a = ap.parse_args()
    runs = 5 if a.quick else max(a.runs, 5)
    plain_runs = 3 if a.quick else runs
    root = Path(a.dir)
    makers = {
        "small": lambda: make_small(root, a.small),
        "big": lambda: make_big(root, a.big_mb, a.each_mb),
    }
    trees = {name: makers[name]() for name in a.trees.split(",")}
    out = root / "out.jsonl"
    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    print(
        f"mayaio: {a.mayaio}; {os.cpu_count()} cores; {runs} rounds (j1, j2 interleaved; "
        f"plain {plain_runs}x) after one untimed warm-up round that samples memory; "
        f"load average at start {load}"
    )
    print(
        "| command | tree | files | MB | run | best wall s | median wall s | MB/s (best) "
        "| median CPU s | CPU s/GB | peak RSS MiB | load before runs |"
    )
    print("|---|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---|")
    summary = []
    for command in a.commands.split(","):
        for name, tree in trees.items():
            paths = sorted(str(p) for p in tree.rglob("*.ma"))
            mb = sum(os.path.getsize(p) for p in paths) / 1e6
            batch = [a.mayaio, "batch", command, str(tree), "--jsonl", str(out), "-q"]
            configs = {
                "plain": ([a.mayaio, command, "--json", *paths], {"RAYON_NUM_THREADS": "1"}),
                "j1": ([*batch, "-j", "1"], None),
                "j2": ([*batch, "-j", "2"], None),
            }
            if a.peer:
                peer = [a.peer, *batch[1:]]
                configs["peer1"] = ([*peer, "-j", "1"], None)
                configs["peer2"] = ([*peer, "-j", "2"], None)
            results: dict[str, list[Run]] = {k: [] for k in configs}
            peaks = {k: timed(cmd, env, sample=True).peak for k, (cmd, env) in configs.items()}
            for i in range(runs):
                for k, (cmd, env) in configs.items():
                    if k == "plain" and i >= plain_runs:
                        continue
                    results[k].append(timed(cmd, env))
            labels = {
                "plain": f"plain `mayaio {command}`, 1 thread",
                "j1": "batch -j 1",
                "j2": "batch -j 2",
                "peer1": "peer build, batch -j 1",
                "peer2": "peer build, batch -j 2",
            }
            for k, rs in results.items():
                walls = [r.wall for r in rs]
                cpu = statistics.median(r.cpu for r in rs)
                loads = " ".join(f"{r.load:.1f}" for r in rs)
                print(
                    f"| {command} | {name} | {len(paths)} | {mb:.0f} | {labels[k]} | "
                    f"{min(walls):.2f} | {statistics.median(walls):.2f} | {mb / min(walls):.0f} | "
                    f"{cpu:.2f} | {cpu / (mb / 1e3):.2f} | {peaks[k] / 2**20:.0f} | {loads} |"
                )
            j1, j2 = results["j1"], results["j2"]
            best_ratio = min(r.wall for r in j1) / min(r.wall for r in j2)
            paired = statistics.median(x.wall / y.wall for x, y in zip(j1, j2))
            cpu_ratio = statistics.median(r.cpu for r in j2) / statistics.median(r.cpu for r in j1)
            plain = min(r.wall for r in results["plain"])
            overhead = (min(r.wall for r in j1) - plain) / len(paths)
            line = (
                f"- {command} {name}: -j 2 speed-up {best_ratio:.2f}x (best walls), "
                f"{paired:.2f}x (median of {len(j1)} paired ratios); CPU of -j 2 / -j 1 "
                f"{cpu_ratio:.2f}; per-file overhead of batch -j 1 {overhead * 1e3:.3f} ms"
            )
            if a.peer:
                cpu = {k: statistics.median(r.cpu for r in rs) for k, rs in results.items()}
                best = {k: min(r.wall for r in rs) for k, rs in results.items()}
                line += (
                    f"; CPU of this build / the peer: -j 1 {cpu['j1'] / cpu['peer1']:.2f}, "
                    f"-j 2 {cpu['j2'] / cpu['peer2']:.2f}; peer -j 2 speed-up "
                    f"{best['peer1'] / best['peer2']:.2f}x"
                )
            summary.append(line)
    print()
    print("\n".join(summary))
    print(f"load average at the end {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
