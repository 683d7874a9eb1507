"""Cross-checks of mayaio.image against the real OpenImageIO (the PyPI ``openimageio``).

- Every Maya IFF image of the shared corpus that OpenImageIO reads: identical pixels and Z.
- Files OpenImageIO writes (8/16-bit, RGB/RGBA, with Z, both compressions, sizes around
  tile edges) read correctly, including its two buggy kinds (with a warning).
- Files mayaio writes read back identically in OpenImageIO, and are byte-identical to
  OpenImageIO's output wherever OpenImageIO has no bug.
"""

from __future__ import annotations

import itertools
import os
from pathlib import Path
from typing import Any, Optional

import numpy as np
import pytest

import mayaio.image as mi
from conftest import REQUIRE_SHARED, shared_path

try:
    import OpenImageIO as oiio
except ImportError:  # pragma: no cover - CI installs it (requirements-dev.txt)
    if REQUIRE_SHARED or os.environ.get("MAYAIO_REQUIRE_OIIO") == "1":
        raise
    pytest.skip("OpenImageIO (pip install openimageio) is not installed", allow_module_level=True)

SIZES = [(1, 1), (3, 2), (63, 63), (64, 64), (65, 65), (130, 130), (65, 130)]


def maya_images() -> list[Path]:
    root = shared_path("corpus", "iff")
    files = sorted(
        p
        for p in root.rglob("*.iff")
        if p.read_bytes()[:4] == b"FOR4" and p.read_bytes()[8:12] == b"CIMG"
    )
    assert len(files) >= 11, files
    return files


def oiio_read(path: Path) -> tuple[Optional[np.ndarray], Optional[np.ndarray], Any]:
    """OpenImageIO's pixels (native type) and Z (float), or (None, None, error)."""
    inp = oiio.ImageInput.open(str(path))
    if inp is None:
        return None, None, oiio.geterror()
    try:
        spec = inp.spec()
        z_index = spec.channelindex("Z")
        ncolour = spec.nchannels - (1 if z_index >= 0 else 0)
        fmt = "uint16" if spec.format == oiio.UINT16 else "uint8"
        colour = inp.read_image(0, 0, 0, ncolour, fmt)
        if colour is None:
            return None, None, inp.geterror()
        depth = inp.read_image(0, 0, z_index, z_index + 1, "float") if z_index >= 0 else None
        return colour, None if depth is None else depth[..., 0], None
    finally:
        inp.close()


@pytest.mark.parametrize("path", maya_images(), ids=lambda p: p.name)
def test_corpus_pixels_equal_openimageio(path: Path) -> None:
    colour, depth, error = oiio_read(path)
    if error is not None:
        # What OpenImageIO refuses, mayaio refuses too, with a location.
        with pytest.raises(mi._native.FormatError) as info:
            mi.read(path)
        assert info.value.offset is not None and str(path) in str(info.value)
        return
    img = mi.read(path)
    assert img.pixels is not None
    assert img.pixels.dtype == colour.dtype
    np.testing.assert_array_equal(img.pixels, colour)
    if depth is None:
        assert img.depth is None
    else:
        np.testing.assert_array_equal(img.depth, depth)


@pytest.mark.parametrize(
    "name",
    ["ps_testcard_rgba_maya", "ps_testcard_rgba16_maya", "blue_noise_rgba8", "blue_noise_rgba16"],
)
def test_kde_references_through_openimageio_mind_premultiplication(name: str) -> None:
    """KDE's PNGs (and the Photoshop-written IFFs) hold straight alpha; OpenImageIO's PNG
    reader premultiplies unless asked not to."""
    base = shared_path("corpus", "iff", "kde", name + ".iff")
    img = mi.read(base)
    assert img.pixels is not None
    png = str(base.with_suffix(".png"))
    straight_cfg = oiio.ImageSpec()
    straight_cfg.attribute("oiio:UnassociatedAlpha", 1)
    inp = oiio.ImageInput.open(png, straight_cfg)
    straight = inp.read_image(format="unknown")
    inp.close()
    np.testing.assert_array_equal(img.pixels, straight)
    inp = oiio.ImageInput.open(png)
    associated = inp.read_image(format="unknown").astype(np.int64)
    inp.close()
    ours = mi.premultiply(img.pixels).astype(np.int64)
    # OpenImageIO premultiplies in float; allow its rounding to differ by one.
    assert np.abs(ours - associated).max() <= 1
    assert (ours == associated).mean() > 0.99


def render(
    w: int, h: int, channels: int, bits: int, with_z: bool, seed: int
) -> tuple[np.ndarray, Optional[np.ndarray]]:
    """A deterministic premultiplied "render": soft disc, gradients, noise, flat areas."""
    rng = np.random.default_rng(seed)
    top = 255 if bits == 8 else 65535
    y, x = np.mgrid[0:h, 0:w].astype(np.float64)
    r = np.hypot(x - w / 2, y - h / 2) / max(1.0, min(w, h) / 2)
    alpha = np.clip((1.0 - r) * 3.0, 0.0, 1.0)
    grad = np.stack([x / max(1, w - 1), y / max(1, h - 1), 0.5 + 0.0 * x], axis=-1)
    noise = rng.random((h, w, 3)) * 0.15
    colour = np.clip(grad * 0.8 + noise, 0, 1)
    colour[:, : w // 4] = 0.25  # a flat band
    if channels == 4:
        colour = colour * alpha[..., None]
        px = np.concatenate([colour, alpha[..., None]], axis=-1)
    else:
        px = colour
    pixels = np.round(px * top).astype(np.uint8 if bits == 8 else np.uint16)
    depth = None
    if with_z:
        distance = 10.0 + 5.0 * r + rng.random((h, w))
        depth = np.where(alpha > 0, -1.0 / distance, 0.0).astype(np.float32)
    return pixels, depth


def oiio_write(
    path: Path, pixels: np.ndarray, depth: Optional[np.ndarray], compression: str, **attrs: str
) -> None:
    h, w, c = pixels.shape
    fmt = "uint8" if pixels.dtype == np.uint8 else "uint16"
    nch = c + (1 if depth is not None else 0)
    spec = oiio.ImageSpec(w, h, nch, fmt)
    spec.attribute("compression", compression)
    for k, v in attrs.items():
        spec.attribute(k, v)
    if depth is None:
        data: np.ndarray = pixels
    else:
        spec.channelnames = ("R", "G", "B", "A", "Z") if c == 4 else ("R", "G", "B", "Z")
        spec.z_channel = c
        if c == 4:
            spec.alpha_channel = 3
        top = float(np.iinfo(pixels.dtype).max)
        data = np.concatenate([pixels.astype(np.float32) / top, depth[..., None]], axis=-1)
    out = oiio.ImageOutput.create(str(path))
    assert out.open(str(path), spec), out.geterror()
    assert out.write_image(data), out.geterror()
    out.close()


KINDS = list(itertools.product([8, 16], [3, 4], [False, True], ["rle", "none"]))


def kind_id(kind: tuple[int, int, bool, str]) -> str:
    bits, c, z, comp = kind
    return f"{'RGB' if c == 3 else 'RGBA'}{bits}{'Z' if z else ''}-{comp}"


def oiio_bugs(pixels: np.ndarray, compression: str, img_file: mi.ImageFile) -> set[str]:
    """Which of OpenImageIO's writer bugs a file it wrote can show."""
    bugs = set()
    tiles = img_file.tiles("colour")
    c = pixels.shape[2]
    if pixels.dtype == np.uint16 and c == 4 and any(t["encoding"] == "rle" for t in tiles):
        alpha = pixels[..., 3]
        if ((alpha >> 8) != (alpha & 0xFF)).any():
            bugs.add("oiio-alpha-byte-order")
    for t in tiles:
        if t["encoding"] == "raw" and t["size"] % 4:
            bugs.add("oiio-raw-tile-size")
    return bugs


@pytest.mark.parametrize("kind", KINDS, ids=kind_id)
def test_files_openimageio_writes_read_correctly(
    tmp_path: Path, kind: tuple[int, int, bool, str]
) -> None:
    bits, c, with_z, compression = kind
    warned = set()
    for i, (w, h) in enumerate(SIZES):
        pixels, depth = render(w, h, c, bits, with_z, seed=i)
        path = tmp_path / f"{w}x{h}.iff"
        oiio_write(path, pixels, depth, compression)
        with mi.open(path) as f:
            img = f.read()
            warnings = {d["code"] for d in f.info["warnings"]}
            expected = oiio_bugs(pixels, compression, f)
        np.testing.assert_array_equal(img.pixels, pixels, err_msg=f"{w}x{h}")
        if with_z:
            np.testing.assert_array_equal(img.depth, depth, err_msg=f"{w}x{h}")
        else:
            assert img.depth is None
        # Each buggy file says so; clean files say nothing.
        assert warnings == expected, (w, h)
        warned |= warnings
        if "oiio-raw-tile-size" in warnings:
            # OpenImageIO cannot read its own file back; mayaio can.
            colour, _, error = oiio_read(path)
            assert error is not None or colour is None or not np.array_equal(colour, pixels)
    if bits == 16 and c == 4 and compression == "rle":
        assert "oiio-alpha-byte-order" in warned
    if c == 3 and compression == "none":
        assert "oiio-raw-tile-size" in warned


@pytest.mark.parametrize("kind", KINDS, ids=kind_id)
def test_files_mayaio_writes_read_back_in_openimageio(
    tmp_path: Path, kind: tuple[int, int, bool, str]
) -> None:
    bits, c, with_z, compression = kind
    for i, (w, h) in enumerate(SIZES):
        pixels, depth = render(w, h, c, bits, with_z, seed=100 + i)
        path = tmp_path / f"{w}x{h}.iff"
        mi.write(path, pixels, depth=depth, compression=compression)
        colour, z, error = oiio_read(path)
        assert error is None, error
        np.testing.assert_array_equal(colour, pixels, err_msg=f"{w}x{h}")
        if with_z:
            np.testing.assert_array_equal(z, depth, err_msg=f"{w}x{h}")


@pytest.mark.parametrize("kind", KINDS, ids=kind_id)
def test_byte_identical_to_openimageio_where_it_has_no_bug(
    tmp_path: Path, kind: tuple[int, int, bool, str]
) -> None:
    bits, c, with_z, compression = kind
    identical = 0
    for i, (w, h) in enumerate(SIZES):
        pixels, depth = render(w, h, c, bits, with_z, seed=200 + i)
        theirs = tmp_path / f"oiio-{w}x{h}.iff"
        oiio_write(theirs, pixels, depth, compression)
        with mi.open(theirs) as f:
            buggy = oiio_bugs(pixels, compression, f) or {d["code"] for d in f.info["warnings"]}
        ours = mi.encode(pixels, depth=depth, compression=compression)
        if buggy:
            assert ours != theirs.read_bytes()
            continue
        assert ours == theirs.read_bytes(), f"{w}x{h}"
        identical += 1
    assert identical >= 1
    # With metadata as OpenImageIO writes it (AUTH, DATE).
    pixels, depth = render(65, 65, c, bits, with_z, seed=7)
    theirs = tmp_path / "meta.iff"
    oiio_write(
        theirs, pixels, depth, compression, Artist="td on farm", DateTime="2024:03:01 12:00:00"
    )
    with mi.open(theirs) as f:
        if oiio_bugs(pixels, compression, f):
            return
        assert f.info["metadata"]["author"] == "td on farm"
        assert f.info["date_iso"] == "2024-03-01T12:00:00"
    ours = mi.encode(
        pixels,
        depth=depth,
        compression=compression,
        metadata={"author": "td on farm", "date": "2024:03:01 12:00:00"},
    )
    assert ours == theirs.read_bytes()


def test_rle_packing_identical_on_hard_cases(tmp_path: Path) -> None:
    """Runs of every length around 128, pairs, triples and literals at the 128 limit."""
    row = []
    for n in [1, 2, 3, 127, 128, 129, 130, 255, 256, 257]:
        row += [n % 251] * n
        row += list(range(7, 7 + (n % 5)))
    rng = np.random.default_rng(3)
    values = np.array(row * 3 + list(rng.integers(0, 3, 3000)), dtype=np.uint8)
    w, h = 64, len(values) // 64
    pixels = np.stack([values[: w * h].reshape(h, w)] * 3, axis=-1)
    pixels[..., 1] = np.roll(pixels[..., 1], 5)
    theirs = tmp_path / "hard.iff"
    oiio_write(theirs, pixels, None, "rle")
    assert mi.encode(pixels) == theirs.read_bytes()
