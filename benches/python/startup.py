"""Start-up cost of the `mayaio` command: the native binary the wheel installs, against
`python -m mayaio` and a Python console script (what the package shipped before).

Usage: ``python benches/python/startup.py [--runs 50]`` (in the venv the package is
installed in). Reports the median and best wall time of ``mayaio --version``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import sysconfig
import tempfile
import time


def measure(cmd: list[str], runs: int) -> tuple[float, float]:
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        subprocess.run(cmd, stdout=subprocess.DEVNULL, check=True)
        times.append(time.perf_counter() - t)
    return statistics.median(times), min(times)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=50)
    a = ap.parse_args()
    native = os.path.join(sysconfig.get_path("scripts"), "mayaio")
    with tempfile.TemporaryDirectory() as d:
        # A console script as pip writes them for `mayaio = "mayaio._cli:main"`.
        script = os.path.join(d, "mayaio-console-script")
        with open(script, "w") as f:
            f.write(
                f"#!{sys.executable}\nimport sys\nfrom mayaio._cli import main\nsys.exit(main())\n"
            )
        os.chmod(script, 0o755)
        rows = [
            ("native binary (installed `mayaio`)", [native, "--version"]),
            ("`python -m mayaio`", [sys.executable, "-m", "mayaio", "--version"]),
            ("Python console script", [script, "--version"]),
        ]
        print("| command | median ms | best ms |")
        print("|---|---:|---:|")
        base = None
        for label, cmd in rows:
            med, low = measure(cmd, a.runs)
            base = base or med
            print(f"| {label} | {med * 1e3:.1f} | {low * 1e3:.1f} |")


if __name__ == "__main__":
    main()
