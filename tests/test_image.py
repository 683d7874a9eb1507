"""mayaio.image: the Python API and the ``mayaio image`` / ``mayaio convert`` commands."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import mayaio
import mayaio.image as mi
from conftest import run_mayaio, shared_path


def corpus(*parts: str) -> Path:
    return shared_path("corpus", "iff", *parts)


def gradient(w: int, h: int, c: int, dtype: type = np.uint8) -> np.ndarray:
    top = np.iinfo(dtype).max
    y, x = np.mgrid[0:h, 0:w]
    planes = [(x * 7 + y * 3 + k * 50) % (top + 1) for k in range(c)]
    return np.stack(planes, axis=-1).astype(dtype)


def test_rows_are_top_down_in_the_api_and_bottom_up_in_the_file() -> None:
    pixels = np.array([[[10]], [[200]]], dtype=np.uint8)  # 1 wide, 2 tall: top 10, bottom 200
    data = mi.encode(pixels, compression="none")
    tile = data.index(b"RGBA")
    # Tile coordinates x1 y1 x2 y2, then samples from the bottom row up.
    assert data[tile + 8 : tile + 16] == bytes([0, 0, 0, 0, 0, 0, 0, 1])
    assert data[tile + 16 : tile + 18] == bytes([200, 10])
    img = mi.read(data)
    assert img.pixels[0, 0, 0] == 10 and img.pixels[1, 0, 0] == 200
    with mi.open(data) as f:
        assert f.pixel(0, 0)["values"] == [10]
        assert f.pixel(0, 0)["file_row"] == 1


@pytest.mark.parametrize("channels,c", [("RGB", 3), ("RGBA", 4), ("Y", 1), ("YA", 2), ("A", 1)])
@pytest.mark.parametrize("dtype", [np.uint8, np.uint16])
def test_write_read_round_trip(tmp_path: Path, channels: str, c: int, dtype: type) -> None:
    pixels = gradient(130, 67, c, dtype)
    depth = -1.0 / (1.0 + gradient(130, 67, 1, np.uint8)[..., 0].astype(np.float32))
    path = tmp_path / "out.iff"
    mi.write(path, pixels, depth=depth, channels=channels)  # pathlib works
    img = mi.read(path)
    assert img.channels == tuple(channels)
    assert img.pixels.dtype == dtype and img.pixels.shape == (67, 130, c)
    np.testing.assert_array_equal(img.pixels, pixels)
    np.testing.assert_array_equal(img.depth, depth)
    assert img.info["bits"] == (8 if dtype == np.uint8 else 16)
    assert img.info["row_order"] == "top-down"
    assert mi.read(path.read_bytes()).pixels.tobytes() == pixels.tobytes()


def test_depth_only_maps_and_distance(tmp_path: Path) -> None:
    depth = np.zeros((40, 70), np.float32)
    depth[10:30, 20:50] = -1.0 / 12.5
    path = tmp_path / "shadow.SM.iff"
    mi.write(path, depth=depth)
    img = mi.read(path)
    assert img.pixels is None and img.channels == ()
    np.testing.assert_array_equal(img.depth, depth)
    d = img.distance()
    assert np.isnan(d[0, 0]) and d[15, 30] == pytest.approx(12.5)
    stats = mi.open(path).depth_stats()
    assert stats["hits"] == 600 and stats["nearest"] == pytest.approx(12.5)
    assert mi.info(path)["layout"] == "none"


def test_float_and_bit_conversion_on_write() -> None:
    f = np.linspace(0, 1, 64 * 3).reshape(8, 8, 3).astype(np.float32)
    img16 = mi.read(mi.encode(f))
    assert img16.pixels.dtype == np.uint16 and img16.pixels.max() == 65535
    img8 = mi.read(mi.encode(f, bits=8))
    assert img8.pixels.dtype == np.uint8 and img8.pixels.max() == 255
    down = mi.read(mi.encode(img16.pixels, bits=8))
    np.testing.assert_array_equal(down.pixels, img8.pixels)
    with pytest.raises(TypeError):
        mi.encode(np.zeros((2, 2, 3), np.int32))
    with pytest.raises(ValueError, match="channels"):
        mi.encode(np.zeros((2, 2, 5), np.uint8))
    with pytest.raises(ValueError, match="need 4 samples"):
        mi.encode(np.zeros((2, 2, 3), np.uint8), channels="RGBA")
    with pytest.raises(ValueError, match="depth is"):
        mi.encode(np.zeros((2, 2, 3), np.uint8), depth=np.zeros((3, 2), np.float32))


def test_metadata_round_trip(tmp_path: Path) -> None:
    meta = {
        "author": "td on farm42",
        "date": "now",
        "history": "mayaBatch -render scene.mb",
        "maya_version": "Maya cut 202405150955",
        "version": True,
        "clip_planes": {"values": [0.5, 800.0], "byte_order": "little-endian"},
        "eye_ratios": [0.4, 0.3],
    }
    path = tmp_path / "m.iff"
    mi.write(path, gradient(20, 10, 4), metadata=meta)
    m = mi.info(path)["metadata"]
    assert m["author"] == "td on farm42" and m["history"] == "mayaBatch -render scene.mb"
    assert m["version"] == 0x00010001 and m["maya_version"].startswith("Maya cut")
    assert m["clip_planes"] == {"values": [0.5, 800.0], "byte_order": "little-endian"}
    assert m["eye_ratios"]["byte_order"] == "big-endian"
    assert len(m["date"].split()) == 5
    # What read() reports can be written back.
    again = tmp_path / "again.iff"
    mi.read(path).write(again, metadata=mi.info(path)["metadata"])
    assert mi.info(again)["metadata"]["clip_planes"] == m["clip_planes"]
    with pytest.raises(ValueError, match="unknown metadata key"):
        mi.encode(gradient(2, 2, 3), metadata={"autor": "typo"})


def test_regions_rows_lines_tiles_pixels() -> None:
    path = corpus("cortex", "image.iff")
    whole = mi.read(path)
    with mi.open(path) as f:
        assert (f.width, f.height, f.channels) == (640, 480, ("R", "G", "B", "A"))
        region = f.read_region(100, 30, 77, 200)
        np.testing.assert_array_equal(region.pixels, whole.pixels[30:230, 100:177])
        rows = f.read_rows(470, 10)
        np.testing.assert_array_equal(rows.pixels, whole.pixels[470:])
        lines = list(f.lines())
        assert [ln.y for ln in lines] == list(range(480))
        np.testing.assert_array_equal(np.stack([ln.pixels for ln in lines]), whole.pixels)
        tiles = f.tiles()
        assert len(tiles) == 80 and tiles[0]["rect"] == {"x1": 0, "y1": 0, "x2": 63, "y2": 63}
        t = f.read_tile(17)
        np.testing.assert_array_equal(
            t.pixels, whole.pixels[t.y : t.y + t.height, t.x : t.x + t.width]
        )
        p = f.pixel(320, 240)
        assert p["values"] == whole.pixels[240, 320].tolist()
        single = f.read(threads=1)
        np.testing.assert_array_equal(single.pixels, whole.pixels)
        with pytest.raises(ValueError):
            f.read_region(600, 0, 41, 1)
    with pytest.raises(ValueError, match="closed"):
        f.read()


def test_zoom_and_lookup_tables() -> None:
    path = corpus("cortex", "image.iff")
    whole = mi.read(path)
    half = mi.read(path, zoom=-2)
    assert half.pixels.shape == (240, 320, 4)
    block = whole.pixels[:2, :2].reshape(-1, 4).astype(int)
    assert half.pixels[0, 0].tolist() == ((block.sum(0) + 2) // 4).tolist()
    double = mi.read(path, zoom=2)
    assert double.pixels.shape == (960, 1280, 4)
    np.testing.assert_array_equal(double.pixels[::2, ::2], whole.pixels)
    inverted = mi.read(path, lut=np.arange(255, -1, -1))
    np.testing.assert_array_equal(inverted.pixels[..., :3], 255 - whole.pixels[..., :3])
    np.testing.assert_array_equal(inverted.pixels[..., 3], whole.pixels[..., 3])
    bright = mi.read(path, gamma=2.2)
    assert (bright.pixels[..., :3].astype(int) >= whole.pixels[..., :3]).all()
    with pytest.raises(ValueError):
        mi.read(path, lut=np.zeros(65536, np.uint16))


def test_premultiply_helpers() -> None:
    px = np.array([[[200, 100, 50, 128], [10, 20, 30, 0]]], np.uint8)
    pre = mi.premultiply(px)
    assert pre[0, 0].tolist() == [100, 50, 25, 128] and pre[0, 1].tolist() == [0, 0, 0, 0]
    assert mi.unpremultiply(pre)[0, 0].tolist() == [199, 100, 50, 128]


def test_hostile_and_foreign_files_raise_located_errors(tmp_path: Path) -> None:
    for name in ["bad_rgba_chunk_size.iff", "bomb-46341.iff", "zbuffer_only.iff"]:
        with pytest.raises(mayaio.FormatError) as e:
            mi.read(corpus("oiio-testsuite", name))
        assert e.value.offset is not None and e.value.source.endswith(name)
    with pytest.raises(mayaio.FormatError, match="not a Maya IFF image: FORM ILBM") as e:
        mi.open(corpus("kde", "ham8.iff"))
    assert isinstance(e.value, ValueError) and e.value.offset == 0
    with pytest.raises(FileNotFoundError):
        mi.read(tmp_path / "missing.iff")


def test_truncated_files_never_crash() -> None:
    data = mi.encode(gradient(130, 70, 4), depth=np.full((70, 130), -0.1, np.float32))
    for cut in list(range(0, 200)) + list(range(200, len(data), 97)):
        with pytest.raises(mayaio.FormatError):
            mi.read(data[:cut])
    # Flipped bytes: either a located error or a (possibly different) picture.
    for i in range(0, len(data), 53):
        bad = bytearray(data)
        bad[i] ^= 0xA5
        try:
            mi.read(bytes(bad))
        except mayaio.FormatError as e:
            assert e.offset is not None


def test_65535_square_header_fails_fast() -> None:
    data = bytearray(mi.encode(np.zeros((64, 64, 3), np.uint8)))
    tbhd = data.index(b"TBHD") + 8
    data[tbhd : tbhd + 8] = (65535).to_bytes(4, "big") * 2
    with pytest.raises(mayaio.FormatError, match="covering"):
        mi.read(bytes(data))


def test_atomic_writes_keep_the_old_file_on_failure(tmp_path: Path) -> None:
    path = tmp_path / "keep.iff"
    mi.write(path, gradient(8, 8, 3))
    before = path.read_bytes()
    with pytest.raises(ValueError):
        mi.write(path, np.zeros((8, 8, 6), np.uint8))
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["keep.iff"]


@pytest.mark.parametrize("ext", ["png", "tif", "exr", "ppm", "pgm", "jpg"])
def test_convert_to_and_from_other_formats(tmp_path: Path, ext: str) -> None:
    pixels = gradient(65, 33, 4)
    depth = np.where(pixels[..., 0] > 100, -0.05, 0.0).astype(np.float32)
    src = tmp_path / "src.iff"
    mi.write(src, pixels, depth=depth)
    dst = tmp_path / f"out.{ext}"
    report = mi.convert(src, dst)
    assert report["output_format"] in {ext, "tiff", "jpeg"}
    assert report["depth_dropped"] == (ext not in ("exr",))
    back = tmp_path / "back.iff"
    mi.convert(dst, back, bits=8)
    img = mi.read(back)
    if ext in ("png", "tif", "exr"):
        np.testing.assert_array_equal(img.pixels, pixels)
    if ext == "exr":
        np.testing.assert_array_equal(img.depth, depth)
    if ext == "ppm":
        np.testing.assert_array_equal(img.pixels, pixels[..., :3])
    if ext == "pgm":
        assert img.channels == ("Y",)
    if ext == "jpg":
        assert img.channels == ("R", "G", "B")
        assert np.abs(img.pixels.astype(int) - pixels[..., :3]).mean() < 6


def test_convert_depth_pictures(tmp_path: Path) -> None:
    depth = np.zeros((20, 30), np.float32)
    depth[:, 10:] = -1.0 / np.linspace(5, 50, 20, dtype=np.float32)[:, None]
    src = tmp_path / "z.iff"
    mi.write(src, gradient(30, 20, 3), depth=depth)
    mi.convert(src, tmp_path / "colour.png", depth_to=tmp_path / "depth.png")
    pic = mi.convert(tmp_path / "depth.png", tmp_path / "depth.iff")
    assert pic["input_format"] == "png"
    z = mi.read(tmp_path / "depth.iff").pixels[..., 0]
    assert (z[:, :10] == 0).all()  # nothing hit: black
    assert z[0, 10] == 255 and z[-1, 10] == 32  # near white, far dark gray
    mi.convert(src, tmp_path / "only.png", depth="picture")
    mi.convert(tmp_path / "only.png", tmp_path / "only.iff")
    np.testing.assert_array_equal(
        mi.read(tmp_path / "only.iff").pixels, mi.read(tmp_path / "depth.iff").pixels
    )


def test_preview_has_panels(tmp_path: Path) -> None:
    out = mi.preview(corpus("oiio-testsuite", "tiny_rgba16z.iff"), tmp_path / "p.png")
    mi.convert(out, tmp_path / "p.iff")
    img = mi.read(tmp_path / "p.iff")
    assert img.pixels.shape == (1, 3 + 2 * 4, 3)  # colour, alpha, Z with 4-px gaps


# --- the command -------------------------------------------------------------------------


def test_cli_info_json_and_text() -> None:
    files = [corpus("cortex", "image.iff"), corpus("oiio-testsuite", "tiny_rgba16z.iff")]
    r = run_mayaio("image", "info", "--json", "--stats", *files)
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert [o["width"] for o in out] == [640, 1]
    assert out[0]["metadata"]["clip_planes"]["byte_order"] == "little-endian"
    assert out[0]["stats"]["premultiplied_consistent"] is True
    assert out[1]["z_range"]["min"] == 1.5
    r = run_mayaio("image", "info", files[0])
    text = r.stdout.decode()
    assert "640x480 RGBA 8-bit" in text and "top-down" in text and "little-endian" in text
    r = run_mayaio("image", "info", files[0], corpus("kde", "ham8.iff"))
    assert r.returncode == 1
    assert b"not a Maya IFF image: FORM ILBM" in r.stderr


def test_cli_pixel() -> None:
    f = corpus("oiio-testsuite", "tiny_rgba16z.iff")
    r = run_mayaio("image", "pixel", f, "0", "0", "--json")
    assert r.returncode == 0
    p = json.loads(r.stdout)
    assert p["values"] == [1000, 2000, 3000, 4000] and p["depth"] == 1.5
    r = run_mayaio("image", "pixel", f, "1", "0")
    assert r.returncode == 2 and b"counted from the top" in r.stderr
    r = run_mayaio("image", "pixel", "--help")
    assert b"TOP-LEFT" in r.stdout


def test_cli_view_and_convert(tmp_path: Path) -> None:
    src = corpus("cortex", "image.iff")
    out = tmp_path / "v.png"
    r = run_mayaio("image", "view", src, "-o", out)
    assert r.returncode == 0 and r.stdout.decode().strip() == str(out)
    assert out.read_bytes()[:4] == b"\x89PNG"
    exr = tmp_path / "c.exr"
    r = run_mayaio("convert", src, exr)
    assert r.returncode == 0 and r.stdout == b"", r.stderr
    back = tmp_path / "back.iff"
    assert run_mayaio("convert", exr, back, "--bits", "8").returncode == 0
    np.testing.assert_array_equal(mi.read(back).pixels, mi.read(src).pixels)
    r = run_mayaio("convert", src, tmp_path / "x.unknown")
    assert r.returncode == 2 and b"--format" in r.stderr
    r = run_mayaio("convert", corpus("kde", "ham8.iff"), tmp_path / "x.png")
    assert r.returncode == 1
