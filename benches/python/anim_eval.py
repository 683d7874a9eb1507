"""Batch curve evaluation from Python: mayaio.anim.Curve.evaluate against NumPy.

The peer is the obvious vectorised NumPy evaluation of the same non-weighted (Hermite)
curve: ``np.searchsorted`` for the spans, then the cubic in each span. Both get the same
sorted float64 times and must agree to 1e-9; times are the best of five runs.

Run: ``python benches/python/anim_eval.py`` (after ``maturin develop --release``; ``make
bench`` does both).
"""

from __future__ import annotations

import time

import numpy as np

import mayaio.anim

SAMPLES = 1_000_000


def numpy_hermite(curve: mayaio.anim.Curve, t: np.ndarray) -> np.ndarray:
    """Hermite spans from the curve's resolved tangents (slopes), in NumPy."""
    kt, kv = curve.times, curve.values
    tin, tout = curve.in_tangents, curve.out_tangents
    m_out = np.divide(tout[:, 1], tout[:, 0], out=np.zeros(len(kt)), where=tout[:, 0] != 0)
    m_in = np.divide(tin[:, 1], tin[:, 0], out=np.zeros(len(kt)), where=tin[:, 0] != 0)
    i = np.clip(np.searchsorted(kt, t, side="right") - 1, 0, len(kt) - 2)
    t0, t1, v0, v1 = kt[i], kt[i + 1], kv[i], kv[i + 1]
    dx = t1 - t0
    d = t - t0
    dy = v1 - v0
    d1, d2 = dx * m_out[i], dx * m_in[i + 1]
    c3 = (d1 + d2 - 2 * dy) / dx**3
    c2 = (3 * dy - 2 * d1 - d2) / dx**2
    out = ((c3 * d + c2) * d + m_out[i]) * d + v0
    return np.where(t <= kt[0], kv[0], np.where(t >= kt[-1], kv[-1], out))


def best(fn, *args) -> float:
    runs = []
    for _ in range(5):
        start = time.perf_counter()
        fn(*args)
        runs.append(time.perf_counter() - start)
    return min(runs)


def main() -> None:
    print(f"{'curve':<22}{'mayaio Melem/s':>16}{'NumPy Melem/s':>16}{'ratio':>8}")
    for keys in (10, 1000):
        kt = np.arange(keys) / 24.0
        kv = np.sin(np.arange(keys) * 0.7) * 10 + np.arange(keys) % 7
        curve = mayaio.anim.Curve.from_arrays(kt, kv, tangent="spline")
        t = np.linspace(kt[0], kt[-1], SAMPLES, endpoint=False)
        ours, theirs = curve.evaluate(t), numpy_hermite(curve, t)
        assert np.max(np.abs(ours - theirs)) < 1e-9
        a, b = best(curve.evaluate, t), best(numpy_hermite, curve, t)
        label = f"hermite, {keys} keys"
        ours_rate, numpy_rate = SAMPLES / a / 1e6, SAMPLES / b / 1e6
        print(f"{label:<22}{ours_rate:>16.1f}{numpy_rate:>16.1f}{b / a:>7.1f}x")


if __name__ == "__main__":
    main()
