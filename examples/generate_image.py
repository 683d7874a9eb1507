"""Generates examples/render.iff: a small Maya IFF render written by mayaio itself.

A premultiplied RGBA 8-bit picture (sky gradient, a shaded sphere on a floor, a
transparent corner) with a Z buffer in Maya's convention (-1/distance, 0 where nothing
was hit) and metadata. Deterministic: the file only changes when this script does.
Run by `make examples` (the file is committed).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import mayaio.image as mi

HERE = Path(__file__).resolve().parent


def scene(w: int, h: int) -> tuple[np.ndarray, np.ndarray]:
    y, x = np.mgrid[0:h, 0:w].astype(np.float64)
    u, v = x / (w - 1), y / (h - 1)  # v = 0 at the top row
    rgb = np.stack([0.35 + 0.3 * v, 0.5 + 0.25 * v, 0.85 - 0.2 * v], axis=-1)
    distance = np.full((h, w), np.inf)
    floor = v > 0.62
    rgb[floor] = (0.42, 0.38, 0.33)
    distance[floor] = 4.0 / (v[floor] - 0.55)
    cx, cy, r = 0.42 * w, 0.5 * h, 0.26 * h
    dx, dy = (x - cx) / r, (y - cy) / r
    inside = dx * dx + dy * dy < 1.0
    dz = np.sqrt(np.clip(1.0 - dx * dx - dy * dy, 0.0, 1.0))
    light = np.clip(-0.5 * dx - 0.6 * dy + 0.6 * dz, 0.0, 1.0)
    rgb[inside] = np.stack([0.15 + 0.8 * light, 0.1 + 0.35 * light, 0.08 + 0.2 * light], -1)[inside]
    distance[inside] = 9.0 - 1.5 * dz[inside]
    alpha = np.clip((u + (1 - v) - 0.25) * 6.0, 0.0, 1.0)  # a soft transparent corner
    pixels = np.concatenate([rgb * alpha[..., None], alpha[..., None]], axis=-1)
    depth = np.where(np.isfinite(distance) & (alpha > 0), -1.0 / distance, 0.0)
    return np.round(pixels * 255).astype(np.uint8), depth.astype(np.float32)


def main() -> None:
    pixels, depth = scene(200, 150)
    out = HERE / "render.iff"
    mi.write(
        out,
        pixels,
        depth=depth,
        metadata={
            "author": "mayaio examples",
            "date": "Mon Jan  1 12:00:00 2024",
            "history": "python examples/generate_image.py",
            "clip_planes": [0.1, 1000.0],
        },
    )
    print(f"wrote {out.relative_to(HERE.parent)} ({out.stat().st_size} bytes)")


if __name__ == "__main__":
    main()
