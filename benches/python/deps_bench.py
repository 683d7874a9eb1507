"""`mayaio deps` and `mayaio repath` against `mayaio stats` on the same scene, same run.

Issue 13's speed target: deps and repath of the 52.6 MB generated scene within 2x the time
of `mayaio stats` on it (stats streams the statements; deps and repath read the document's
statements and decode only the values they need, no scene load). Each command is run
``RUNS`` times in turn (interleaved, so load changes hit all alike); the median wall time
is reported with the machine and the load average.

The write forms: ``-o OUT`` replaces the previous run's output (as a farm job rewriting its
output does; replacing frees the old file's blocks inside the rename), ``-o NEW`` writes a
name that does not exist (removed before each run, untimed), ``--in-place`` rewrites a copy
of the scene (put back before each run, untimed), ``-o OUT --json`` also shows the two
sha256 (hashed while the scene is scanned and while it is written). Beside the wall times,
the median CPU time (user + system of the command's threads, from ``getrusage`` of the
children) and its ratio to ``stats``': the load of other jobs changes it less.

Run: ``python benches/python/deps_bench.py [SCENE] [--mayaio PATH]`` (default scene
``/work/bench-data/big50.ma``, default binary ``mayaio`` on PATH; use a release build).

``--phases N`` (Linux, needs ``strace``) instead runs each write form N times under
``strace -f --seccomp-bpf`` (only the traced calls stop; their cost is small against the
run) and prints where the wall time goes, as medians in ms from ``execve``: the temporary
file opened (start-up, input mapped), its first and last ``write`` (the statement split
ends just before the first; the scan and the writer run between them), the final
``fsync`` of the temporary file, the ``rename``, the directory's ``fsync``, ``exit_group``
and the end of the process; with the flushes made while writing (``fdatasync`` count and
their summed time, on the flusher thread) and the load average.
"""

from __future__ import annotations

import argparse
import os
import platform
import re
import resource
import shutil
import statistics
import subprocess
import tempfile
import time
from collections.abc import Callable

RUNS = 7


def run(
    cmd: list[str], ok: tuple[int, ...] = (0, 1), before: Callable[[], None] | None = None
) -> tuple[float, float]:
    """Wall time and CPU time (user + system, of the process and its threads)."""
    if before is not None:
        before()
    cpu0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    took = time.perf_counter() - start
    cpu1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode not in ok:
        raise SystemExit(f"{cmd}: exit {p.returncode}: {p.stderr.decode(errors='replace')}")
    cpu = (cpu1.ru_utime - cpu0.ru_utime) + (cpu1.ru_stime - cpu0.ru_stime)
    return took, cpu


STRACE_LINE = re.compile(r"^(\d+) +(\d+):(\d+):(\d+\.\d+) (.*)$")
STRACE_CALLS = "execve,openat,write,fdatasync,fsync,rename,exit_group"


def phases(cmd: list[str]) -> dict[str, float]:
    """One run under strace: the phase marks (ms from execve) and the flushes' count/time."""
    with tempfile.NamedTemporaryFile(prefix="deps-bench-strace-", suffix=".txt") as log:
        trace = ["strace", "-f", "--seccomp-bpf", "-tt", "-T", "-e", f"trace={STRACE_CALLS}"]
        subprocess.run(
            [*trace, "-o", log.name, *cmd], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
        )
        with open(log.name, encoding="utf-8", errors="replace") as f:
            lines = f.read().splitlines()
    marks: dict[str, float] = {}
    pending: dict[tuple[str, str], float] = {}
    tmp_fd = None
    syncs, sync_ms = 0, 0.0
    t0 = None
    for line in lines:
        m = STRACE_LINE.match(line)
        if not m:
            continue
        pid, rest = m.group(1), m.group(5)
        t = (int(m.group(2)) * 3600 + int(m.group(3)) * 60 + float(m.group(4))) * 1e3
        if t0 is None:
            t0 = t
        at = t - t0
        dur = re.search(r"<(\d+\.\d+)>$", rest)
        took = float(dur.group(1)) * 1e3 if dur else 0.0
        resumed = re.match(r"<\.\.\. (\w+) resumed>", rest)
        call = resumed.group(1) if resumed else rest.split("(", 1)[0]
        if "<unfinished ...>" in rest:
            pending[(pid, call)] = at
            continue
        start = pending.pop((pid, call), at) if resumed else at
        if call == "openat" and ".tmp" in rest and tmp_fd is None:
            tmp_fd = rest.rsplit("= ", 1)[-1].split()[0]
            marks["tmp open"] = start
        elif call == "write" and tmp_fd is not None and not resumed:
            if rest.startswith(f"write({tmp_fd},"):
                marks.setdefault("first write", start)
                marks["last write"] = start
        elif call == "write" and resumed and "first write" in marks:
            marks["last write"] = max(marks["last write"], start)
        elif call == "fdatasync":
            syncs += 1
            sync_ms += took
        elif call == "fsync" and "rename" not in marks:
            marks["fsync"], marks["fsync ms"] = start, took
        elif call == "rename":
            marks["rename"], marks["rename ms"] = start, took
        elif call == "fsync":
            marks["dir fsync"], marks["dir fsync ms"] = start, took
        elif call == "exit_group":
            marks["exit_group"] = start
        marks["end"] = at
    marks["fdatasyncs"], marks["fdatasync ms"] = syncs, sync_ms
    return marks


def print_phases(cases: dict, runs: int) -> None:
    cols = [
        "tmp open",
        "first write",
        "last write",
        "fsync",
        "fsync ms",
        "rename ms",
        "dir fsync ms",
        "exit_group",
        "end",
        "fdatasyncs",
        "fdatasync ms",
    ]
    print(f"load average before: {os.getloadavg()}")
    print(f"{'command':<22}" + "".join(f"{c:>13}" for c in cols))
    for name, (cmd, before) in cases.items():
        if "repath -o" not in name and "in-place" not in name:
            continue
        got: list[dict[str, float]] = []
        for _ in range(runs):
            if before is not None:
                before()
            got.append(phases(cmd))
        row = [statistics.median([g.get(c, float("nan")) for g in got]) for c in cols]
        print(f"{name:<22}" + "".join(f"{v:>13.1f}" for v in row))
    print(f"load average after: {os.getloadavg()}")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("scene", nargs="?", default="/work/bench-data/big50.ma")
    ap.add_argument("--mayaio", default=shutil.which("mayaio") or "mayaio")
    ap.add_argument("--runs", type=int, default=RUNS)
    ap.add_argument("--phases", type=int, default=0, metavar="N")
    a = ap.parse_args()
    exe = a.mayaio
    tmp = tempfile.mkdtemp(prefix="mayaio-deps-bench-")
    out = os.path.join(tmp, "out.ma")
    new = os.path.join(tmp, "new.ma")
    copy = os.path.join(tmp, "copy.ma")
    rule = "--map=C:/Users=/mnt/users"

    def remove_new() -> None:
        if os.path.exists(new):
            os.remove(new)

    def restore_copy() -> None:
        # On disk before the timed run, so that its writeback does not share the run's.
        shutil.copyfile(a.scene, copy)
        fd = os.open(copy, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)

    cases = {
        "stats": ([exe, "stats", a.scene], None),
        "deps": ([exe, "deps", a.scene], None),
        "deps --json": ([exe, "deps", "--json", a.scene], None),
        "repath (report)": ([exe, "repath", a.scene, rule], None),
        "repath -o OUT": ([exe, "repath", a.scene, rule, "-o", out], None),
        "repath -o NEW": ([exe, "repath", a.scene, rule, "-o", new], remove_new),
        "repath --in-place": ([exe, "repath", copy, rule, "--in-place"], restore_copy),
        "repath -o OUT --json": ([exe, "repath", a.scene, rule, "-o", out, "--json"], None),
    }
    if a.phases:
        for cmd, before in cases.values():  # warm the page cache
            run(cmd, before=before)
        print(f"scene: {a.scene}; binary: {exe}; strace phases, median of {a.phases} runs (ms)")
        print_phases(cases, a.phases)
        shutil.rmtree(tmp)
        return
    times: dict[str, list[float]] = {k: [] for k in cases}
    cpus: dict[str, list[float]] = {k: [] for k in cases}
    load_before = os.getloadavg()
    for cmd, before in cases.values():  # warm the page cache
        run(cmd, before=before)
    for _ in range(a.runs):
        for name, (cmd, before) in cases.items():
            took, cpu = run(cmd, before=before)
            times[name].append(took)
            cpus[name].append(cpu)
    size = os.path.getsize(a.scene) / 1e6
    print(f"scene: {a.scene} ({size:.1f} MB); binary: {exe}")
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, {platform.platform()}")
    print(f"load average before: {load_before}, after: {os.getloadavg()}")
    base = statistics.median(times["stats"])
    cpu_base = statistics.median(cpus["stats"])
    # Wall time: what the goal is about; CPU time (user + system of all the command's
    # threads): what the load of other jobs changes less. Disk waits show in neither
    # the CPU column nor its ratio.
    print(
        f"{'command':<22}{'median s':>10}{'min s':>8}{'x stats':>9}{'CPU s':>8}{'CPU x stats':>13}"
    )
    for name, t in times.items():
        m = statistics.median(t)
        c = statistics.median(cpus[name])
        print(f"{name:<22}{m:>10.3f}{min(t):>8.3f}{m / base:>9.2f}{c:>8.3f}{c / cpu_base:>13.2f}")
    shutil.rmtree(tmp)


if __name__ == "__main__":
    main()
