"""Maya IFF read/write speed: mayaio.image against OpenImageIO, in the same process.

Cases (generated here, deterministically, into a temporary folder; never committed):
  render8   4096x4096 RGBA 8-bit RLE, a realistic render (gradients, noise, flat areas)
  rgba16z   2048x2048 RGBA 16-bit + Z, RLE
  raw8      4096x4096 RGBA 8-bit, uncompressed tiles

Read: ``mayaio.image.read(path)`` against ``ImageInput.open(path).read_image(...)`` (colour
in its native type, plus Z as float). Write: ``mayaio.image.write`` against
``ImageOutput.write_image``. Multithreaded and single-threaded (``threads=1`` for mayaio,
``OpenImageIO.attribute("threads", 1)`` for OpenImageIO). Peak memory of one read is
measured in a fresh process.

Usage: python benches/python/image_vs_oiio.py [--quick] [--repeat N]
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Callable, Optional

import numpy as np
import OpenImageIO as oiio

import mayaio
import mayaio.image as mi


def render(w: int, h: int, bits: int, seed: int) -> np.ndarray:
    """A premultiplied render: sky gradient, a lit sphere, a flat floor, film noise."""
    rng = np.random.default_rng(seed)
    top = 255 if bits == 8 else 65535
    y, x = np.mgrid[0:h, 0:w].astype(np.float32)
    u, v = x / w, y / h
    img = np.empty((h, w, 4), np.float32)
    img[..., 0] = 0.25 + 0.35 * v
    img[..., 1] = 0.35 + 0.30 * v
    img[..., 2] = 0.60 + 0.30 * (1 - v)
    img[..., 3] = 1.0
    floor = v > 0.7
    img[floor, :3] = (0.30, 0.28, 0.25)  # flat area
    cx, cy, r = 0.45 * w, 0.45 * h, 0.25 * min(w, h)
    d = np.hypot(x - cx, y - cy) / r
    inside = d < 1
    shade = np.clip(1.0 - d, 0, 1) ** 0.5
    for c, k in enumerate((0.9, 0.4, 0.2)):
        img[..., c] = np.where(inside, k * shade, img[..., c])
    # Transparent corner with a soft edge, premultiplied.
    alpha = np.clip((u + v - 0.15) * 8, 0, 1)
    img[..., 3] = alpha
    img[..., :3] *= alpha[..., None]
    grain = rng.normal(0, 0.01, (h, w, 1)).astype(np.float32) * (~floor)[..., None]
    img[..., :3] = np.clip(img[..., :3] + grain * alpha[..., None], 0, alpha[..., None])
    return np.round(img * top).astype(np.uint8 if bits == 8 else np.uint16)


def depth_for(pixels: np.ndarray) -> np.ndarray:
    h, w = pixels.shape[:2]
    y, x = np.mgrid[0:h, 0:w].astype(np.float32)
    dist = 5.0 + 20.0 * y / h + 2.0 * np.sin(x / 37.0)
    return np.where(pixels[..., 3] > 0, -1.0 / dist, 0.0).astype(np.float32)


def timed(fn: Callable[[], object], repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def oiio_read(path: Path, with_z: bool) -> None:
    inp = oiio.ImageInput.open(str(path))
    spec = inp.spec()
    fmt = "uint16" if spec.format == oiio.UINT16 else "uint8"
    colour = inp.read_image(0, 0, 0, 4, fmt)
    assert colour is not None, inp.geterror()
    if with_z:
        assert inp.read_image(0, 0, 4, 5, "float") is not None
    inp.close()


def oiio_write(
    path: Path, pixels: np.ndarray, depth: Optional[np.ndarray], compression: str
) -> None:
    h, w, c = pixels.shape
    fmt = "uint8" if pixels.dtype == np.uint8 else "uint16"
    spec = oiio.ImageSpec(w, h, c + (depth is not None), fmt)
    spec.attribute("compression", compression)
    data: np.ndarray = pixels
    if depth is not None:
        spec.channelnames = ("R", "G", "B", "A", "Z")
        spec.z_channel = 4
        spec.alpha_channel = 3
        top = float(np.iinfo(pixels.dtype).max)
        data = np.concatenate([pixels.astype(np.float32) / top, depth[..., None]], axis=-1)
    out = oiio.ImageOutput.create(str(path))
    assert out.open(str(path), spec), out.geterror()
    assert out.write_image(data), out.geterror()
    out.close()


def measure(
    name: str,
    tmp: Path,
    path: Path,
    pixels: np.ndarray,
    depth: Optional[np.ndarray],
    compression: str,
    threads: Optional[int],
    repeat: int,
) -> list[tuple[str, str, str, float, float]]:
    """Read and write timings of one case at one thread setting."""
    oiio.attribute("threads", 0 if threads is None else 1)
    label = "all" if threads is None else "1"
    with_z = depth is not None
    ours = timed(lambda: mi.read(path, threads=threads), repeat)
    theirs = timed(lambda: oiio_read(path, with_z), repeat)
    out_ours, out_oiio = tmp / "ours.iff", tmp / "oiio.iff"
    ours_w = timed(
        lambda: mi.write(out_ours, pixels, depth=depth, compression=compression, threads=threads),
        repeat,
    )
    theirs_w = timed(lambda: oiio_write(out_oiio, pixels, depth, compression), repeat)
    return [(name, "read", label, ours, theirs), (name, "write", label, ours_w, theirs_w)]


def peak_rss_mb(code: str) -> float:
    """Peak resident memory growth (MB) of a fresh interpreter running `code`.

    The high-water mark is reset after the imports (``/proc/self/clear_refs``), so the
    figure is what the read itself adds: the decoded buffers, scratch, and the mapped or
    read file.
    """
    script = (
        "import mayaio.image as mi, numpy, OpenImageIO as oiio\n"
        "def kb(key):\n"
        "    for line in open('/proc/self/status'):\n"
        "        if line.startswith(key):\n"
        "            return int(line.split()[1])\n"
        "open('/proc/self/clear_refs', 'w').write('5')\n"
        "base = kb('VmRSS:')\n"
        f"{code}\n"
        "print((kb('VmHWM:') - base) / 1024)\n"
    )
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True)
    return float(out.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="quarter-size images, 2 repeats")
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    scale = 4 if args.quick else 1
    repeat = 2 if args.quick else args.repeat
    cases = [
        ("render8", 4096 // scale, 8, False, "rle"),
        ("rgba16z", 2048 // scale, 16, True, "rle"),
        ("raw8", 4096 // scale, 8, False, "none"),
    ]
    print(f"# {platform.platform()}, {os.cpu_count()} CPUs, Python {platform.python_version()}")
    print(f"# OpenImageIO {oiio.__version__}, mayaio {mayaio.__version__}")
    print(f"# best of {repeat}; seconds; ratio = OpenImageIO time / mayaio time")
    header = f"{'case':<9} {'op':<6} {'threads':<7} {'mayaio':>8} {'OIIO':>8} {'ratio':>6}"
    print(header)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, size, bits, with_z, compression in cases:
            pixels = render(size, size, bits, seed=1)
            depth = depth_for(pixels) if with_z else None
            path = Path(tmp) / f"{name}.iff"
            mi.write(path, pixels, depth=depth, compression=compression)
            check = mi.read(path)
            assert np.array_equal(check.pixels, pixels)
            mb = path.stat().st_size / 1e6
            for threads in (None, 1):
                rows += measure(name, Path(tmp), path, pixels, depth, compression, threads, repeat)
            for r in rows[-4:]:
                ratio = r[4] / r[3]
                print(f"{r[0]:<9} {r[1]:<6} {r[2]:<7} {r[3]:>8.3f} {r[4]:>8.3f} {ratio:>5.1f}x")
            decoded = pixels.nbytes + (depth.nbytes if depth is not None else 0)
            ours_mem = peak_rss_mb(f"img = mi.read({str(path)!r})")
            here = str(Path(__file__).parent)
            theirs_mem = peak_rss_mb(
                f"import sys; sys.path.insert(0, {here!r})\n"
                f"from image_vs_oiio import oiio_read\noiio_read({str(path)!r}, {with_z!r})"
            )
            print(
                f"{name:<9} memory: file {mb:.1f} MB, decoded {decoded / 1e6:.1f} MB; "
                f"peak RSS growth mayaio {ours_mem:.1f} MB, OIIO {theirs_mem:.1f} MB"
            )
    oiio.attribute("threads", 0)
    worst = min(r[4] / r[3] for r in rows)
    print(f"# slowest ratio: {worst:.1f}x")


if __name__ == "__main__":
    main()
