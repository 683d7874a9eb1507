"""Maya IFF images: read, write, convert and inspect renders, textures, depth and shadow maps.

Row order: every array here has its TOP row first (``pixels[0]`` is the top of the
picture), and pixel coordinates count from the top-left corner. Maya IFF files store rows
bottom-up; the reader and writer flip, so you never see file order.

- ``pixels``: ``H x W x C`` numpy array, ``uint8`` or ``uint16``; channels ``R G B A``,
  ``R G B``, ``Y`` (grayscale), ``Y A`` or ``A`` (see :attr:`Image.channels`).
- ``depth``: ``H x W`` ``float32`` array of the stored Z values. Maya stores ``1/z`` in
  camera space: objects are negative, ``0`` means nothing was hit, and the distance to the
  camera is ``-1/Z`` (:meth:`Image.distance`).
- Maya renders are premultiplied (colour already multiplied by alpha); files from
  Photoshop and others may hold straight alpha. :func:`premultiply` and
  :func:`unpremultiply` convert.

>>> import mayaio.image as mi
>>> img = mi.read("beauty.iff")
>>> img.pixels.shape, img.channels
((480, 640, 4), ('R', 'G', 'B', 'A'))
>>> mi.write("copy.iff", img.pixels, depth=img.depth, metadata={"author": "me"})
>>> with mi.open("huge.iff") as f:
...     for line in f.lines():          # one band of tiles decoded at a time
...         ...
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterator, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native
from ._types import Compression, DepthOutput, ImageFormat, PathLike, Source, TileKind

Region = Tuple[int, int, int, int]

__all__ = [
    "Image",
    "ImageFile",
    "Line",
    "Tile",
    "convert",
    "encode",
    "gamma_lut",
    "info",
    "open",
    "premultiply",
    "preview",
    "read",
    "unpremultiply",
    "write",
]


def _zoom(zoom: Union[int, str, None]) -> Optional[str]:
    if zoom is None:
        return None
    if isinstance(zoom, int) and not isinstance(zoom, bool):
        return str(zoom) if zoom > 0 else f"1/{-zoom}"
    return str(zoom)


def gamma_lut(gamma: float, bits: int = 8) -> np.ndarray:
    """A gamma-correction lookup table (``out = max * (in / max) ** (1 / gamma)``)."""
    if bits not in (8, 16):
        raise ValueError(f"bits must be 8 or 16, not {bits}")
    if not gamma > 0:
        raise ValueError(f"gamma must be positive, not {gamma}")
    top = (1 << bits) - 1
    x = np.arange(top + 1, dtype=np.float64) / top
    table = np.round(top * x ** (1.0 / gamma))
    return table.astype(np.uint8 if bits == 8 else np.uint16)


def _lut(lut: Any) -> Optional[np.ndarray]:
    """Lookup tables as the native layer wants them: N x 256 uint8 or N x 65536 uint16.

    One table corrects every colour channel but alpha; N tables correct N channels.
    """
    if lut is None:
        return None
    table = np.asarray(lut)
    if table.ndim == 1:
        table = table.reshape(1, -1)
    if table.ndim != 2 or table.shape[1] not in (256, 65536):
        raise ValueError(f"lookup tables must have 256 or 65536 entries, not shape {table.shape}")
    dtype = np.uint8 if table.shape[1] == 256 else np.uint16
    if table.min() < 0 or table.max() > np.iinfo(dtype).max:
        raise ValueError("lookup table values do not fit the image's samples")
    return np.ascontiguousarray(table, dtype=dtype)


class Image:
    """A decoded picture: ``pixels`` (H x W x C) and/or ``depth`` (H x W), top row first."""

    def __init__(
        self,
        pixels: Optional[np.ndarray],
        depth: Optional[np.ndarray],
        info: dict[str, Any],
    ) -> None:
        self.pixels = pixels
        self.depth = depth
        self.info = info

    @property
    def channels(self) -> Tuple[str, ...]:
        """Channel names of ``pixels`` in order (``()`` for depth-only images)."""
        return tuple(self.info["channels"]) if self.pixels is not None else ()

    @property
    def width(self) -> int:
        return int((self.pixels if self.pixels is not None else self.depth).shape[1])  # type: ignore[union-attr]

    @property
    def height(self) -> int:
        return int((self.pixels if self.pixels is not None else self.depth).shape[0])  # type: ignore[union-attr]

    @property
    def bits(self) -> Optional[int]:
        """8 or 16 (``None`` for depth-only images)."""
        if self.pixels is None:
            return None
        return 8 if self.pixels.dtype == np.uint8 else 16

    def distance(self) -> Optional[np.ndarray]:
        """Distance to the camera (``1/|Z|``) per pixel, NaN where nothing was hit."""
        if self.depth is None:
            return None
        with np.errstate(divide="ignore"):
            d = 1.0 / np.abs(self.depth.astype(np.float64))
        d[(self.depth == 0) | ~np.isfinite(self.depth)] = np.nan
        return d

    def to_float(self) -> Optional[np.ndarray]:
        """The pixels as float32 in 0..1."""
        if self.pixels is None:
            return None
        return self.pixels.astype(np.float32) / float(np.iinfo(self.pixels.dtype).max)

    def write(self, path: PathLike, **options: Any) -> None:
        """Writes this picture as a Maya IFF image (see :func:`write`)."""
        options.setdefault("channels", "".join(self.channels) or None)
        write(path, self.pixels, depth=self.depth, **options)

    def __repr__(self) -> str:
        parts = [f"{self.width}x{self.height}"]
        if self.pixels is not None:
            parts.append(f"{''.join(self.channels)} {self.bits}-bit")
        if self.depth is not None:
            parts.append("Z")
        return f"<mayaio.image.Image {' '.join(parts)}>"


@dataclass
class Line:
    """One row of an image: ``y`` counts from the top."""

    y: int
    pixels: Optional[np.ndarray]
    depth: Optional[np.ndarray]


@dataclass
class Tile:
    """One decoded tile; ``x, y`` (top-left, top-down) and size place it in the image."""

    kind: str
    index: int
    x: int
    y: int
    width: int
    height: int
    pixels: Optional[np.ndarray]
    depth: Optional[np.ndarray]


class ImageFile:
    """An opened image: the structure is checked, pixels are decoded on demand.

    Use :func:`open`; works as a context manager.
    """

    def __init__(self, native: Any) -> None:
        self._native = native
        self._info: Optional[dict[str, Any]] = None

    def __enter__(self) -> ImageFile:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Releases the file (the mapping goes when the object does)."""
        self._native = None

    def _file(self) -> Any:
        if self._native is None:
            raise ValueError("the image file is closed")
        return self._native

    @property
    def info(self) -> dict[str, Any]:
        """Size, channels, bits, tiles, compression, metadata, warnings."""
        if self._info is None:
            self._info = self._file().info()
        return self._info

    @property
    def name(self) -> str:
        return str(self._file().name)

    @property
    def width(self) -> int:
        return int(self._file().width)

    @property
    def height(self) -> int:
        return int(self._file().height)

    @property
    def channels(self) -> Tuple[str, ...]:
        return tuple(self.info["channels"])

    def read(
        self,
        *,
        region: Optional[Region] = None,
        zoom: Union[int, str, None] = None,
        lut: Any = None,
        gamma: Optional[float] = None,
        colour: bool = True,
        depth: bool = True,
        threads: Optional[int] = None,
        max_pixels: Optional[int] = None,
    ) -> Image:
        """Decodes the image or a ``region=(x, y, width, height)`` (top-down).

        ``zoom``: ``n`` or ``"xn"`` enlarges n times, ``-n`` or ``"1/n"`` reduces (box
        average; depth keeps the nearest surface). ``lut``: lookup tables (one for the
        colour channels, or one per channel) applied while decoding; ``gamma`` builds one.
        ``threads=1`` decodes on the calling thread only. ``max_pixels``: the pixel budget
        a decode may not exceed (``ValueError`` past it; None: the library's default,
        0: none).
        """
        if gamma is not None:
            if lut is not None:
                raise ValueError("give lut or gamma, not both")
            lut = gamma_lut(gamma, self.info.get("bits") or 8)
        pixels, z = self._file().read(
            threads=threads,
            region=region,
            zoom=_zoom(zoom),
            lut=_lut(lut),
            colour=colour,
            depth=depth,
            max_pixels=max_pixels,
        )
        return Image(pixels, z, self.info)

    def read_region(self, x: int, y: int, width: int, height: int, **options: Any) -> Image:
        """Decodes only the tiles under a region (``y`` counts from the top)."""
        return self.read(region=(x, y, width, height), **options)

    def read_rows(self, y: int, count: int, **options: Any) -> Image:
        """Decodes ``count`` full rows from row ``y`` (from the top)."""
        return self.read(region=(0, y, self.width, count), **options)

    def lines(self) -> Iterator[Line]:
        """Every row from the top, decoding one band of tiles at a time."""
        for y0, n in self._file().bands():
            img = self.read_rows(y0, n, threads=1)
            for i in range(n):
                yield Line(
                    y0 + i,
                    None if img.pixels is None else img.pixels[i],
                    None if img.depth is None else img.depth[i],
                )

    def tiles(self, kind: TileKind = "colour") -> list[dict[str, Any]]:
        """The ``"colour"`` (RGBA) or ``"depth"`` (ZBUF) tiles, in file order."""
        return list(self._file().tiles(kind))

    def read_tile(self, index: int, kind: TileKind = "colour") -> Tile:
        """Decodes one tile."""
        pixels, z, (x, y, w, h) = self._file().read_tile(kind, index)
        return Tile(kind, index, x, y, w, h, pixels, z)

    def pixel(self, x: int, y: int) -> dict[str, Any]:
        """Every channel at (x, y), ``y`` from the top: values, normalised, Z, distance."""
        return dict(self._file().pixel(x, y))

    def depth_stats(self) -> Optional[dict[str, Any]]:
        """Z range, hits and distances, or None without a depth buffer."""
        stats = self._file().depth_stats()
        return None if stats is None else dict(stats)

    def set_oiio_alpha_fix(self, on: bool) -> bool:
        """Forces OpenImageIO's 16-bit RGBA RLE alpha byte-order fix on or off.

        Decided from the content by default; returns False (and changes nothing) when the
        file is not laid out like OpenImageIO's output.
        """
        return bool(self._file().set_oiio_alpha_fix(on))

    def __repr__(self) -> str:
        return f"<mayaio.image.ImageFile {self.name!r} {self.width}x{self.height}>"


def open(source: Source) -> ImageFile:
    """Opens an image (a path, logical name or bytes) without decoding pixels."""
    return ImageFile(_native.image_open(source))


def read(source: Source, **options: Any) -> Image:
    """Reads a whole image (or ``region=``, ``zoom=``, ``lut=``/``gamma=``; see
    :meth:`ImageFile.read`)."""
    with open(source) as f:
        return f.read(**options)


def info(source: Source) -> dict[str, Any]:
    """Size, channels, bits, tiles, compression, metadata and warnings, without pixels."""
    with open(source) as f:
        return f.info


def _prepare_pixels(pixels: Any, bits: Optional[int]) -> Optional[np.ndarray]:
    if pixels is None:
        return None
    a = np.asarray(pixels)
    if a.dtype.kind == "f":
        top = 255 if bits == 8 else 65535
        a = np.round(np.clip(np.nan_to_num(a), 0.0, 1.0) * top).astype(
            np.uint8 if top == 255 else np.uint16
        )
    elif a.dtype == np.bool_:
        a = a.astype(np.uint8) * 255
    elif a.dtype not in (np.uint8, np.uint16):
        raise TypeError(
            f"pixels must be uint8, uint16 or float (0..1), not {a.dtype}; cast explicitly"
        )
    if bits == 8 and a.dtype == np.uint16:
        a = ((a.astype(np.uint32) + 128) // 257).astype(np.uint8)
    elif bits == 16 and a.dtype == np.uint8:
        a = a.astype(np.uint16) * 257
    elif bits not in (None, 8, 16):
        raise ValueError(f"bits must be 8 or 16, not {bits}")
    return np.ascontiguousarray(a)


def _prepare_depth(depth: Any) -> Optional[np.ndarray]:
    if depth is None:
        return None
    return np.ascontiguousarray(np.asarray(depth, dtype=np.float32))


def _metadata(metadata: Optional[dict[str, Any]]) -> Optional[str]:
    if metadata is None:
        return None
    # Keys the reader reports but the writer cannot take from a dict are dropped.
    clean = {k: v for k, v in metadata.items() if k not in ("fields", "extra")}
    return json.dumps(clean)


def encode(
    pixels: Any = None,
    depth: Any = None,
    compression: Compression = "rle",
    metadata: Optional[dict[str, Any]] = None,
    *,
    channels: Optional[str] = None,
    bits: Optional[int] = None,
    tile_size: int = 64,
    aspect: Tuple[int, int] = (1, 1),
    origin: Tuple[int, int] = (0, 0),
    threads: Optional[int] = None,
) -> bytes:
    """The bytes of a Maya IFF image (see :func:`write`)."""
    data = _native.image_write(
        None,
        _prepare_pixels(pixels, bits),
        _prepare_depth(depth),
        channels=channels,
        compression=compression,
        metadata=_metadata(metadata),
        tile_size=tile_size,
        aspect=aspect,
        origin=origin,
        threads=threads,
    )
    assert data is not None  # no target: the bytes come back
    return bytes(data)


def write(
    path: PathLike,
    pixels: Any = None,
    depth: Any = None,
    compression: Compression = "rle",
    metadata: Optional[dict[str, Any]] = None,
    *,
    channels: Optional[str] = None,
    bits: Optional[int] = None,
    tile_size: int = 64,
    aspect: Tuple[int, int] = (1, 1),
    origin: Tuple[int, int] = (0, 0),
    threads: Optional[int] = None,
) -> None:
    """Writes a Maya IFF image atomically (the file appears whole or not at all).

    ``pixels``: H x W x C (or H x W) with the top row first; uint8/uint16 as they are,
    floats 0..1 quantised to ``bits`` (default 16). C is 1 (Y), 2 (YA), 3 (RGB) or
    4 (RGBA); ``channels="A"`` writes a one-channel array as alpha. ``depth``: H x W
    stored Z values (Maya's convention: -1/distance, 0 for nothing); alone it makes a
    depth map. ``compression``: ``"rle"`` (tiles stay raw where RLE would not be smaller)
    or ``"none"``. ``metadata`` keys: ``author``, ``date`` (``"now"`` for the current time),
    ``history``, ``maya_version``, ``version`` (``True`` for Maya's FVER 1.1),
    ``clip_planes`` and ``eye_ratios`` (``[a, b]`` or ``info["metadata"]``'s form).
    """
    _native.image_write(
        path,
        _prepare_pixels(pixels, bits),
        _prepare_depth(depth),
        channels=channels,
        compression=compression,
        metadata=_metadata(metadata),
        tile_size=tile_size,
        aspect=aspect,
        origin=origin,
        threads=threads,
    )


def convert(
    src: PathLike,
    dst: PathLike,
    *,
    format: Optional[ImageFormat] = None,
    bits: Optional[int] = None,
    depth: DepthOutput = "keep",
    depth_to: Optional[PathLike] = None,
    depth_range: Optional[Tuple[float, float]] = None,
    compression: Compression = "rle",
    premultiply: bool = False,
    unpremultiply: bool = False,
    quality: int = 95,
) -> dict[str, Any]:
    """Converts between Maya IFF, PNG, TIFF, EXR, PPM/PGM and JPEG (``mayaio convert``).

    ``depth``: ``"keep"`` (IFF, and EXR as a float channel ``Z``), ``"picture"`` (write Z as
    a normalised grayscale picture instead), ``"drop"``. ``depth_to`` also writes the Z
    picture to a file. Returns a report dict.
    """
    return dict(
        _native.image_convert(
            src,
            dst,
            format=format,
            bits=bits,
            depth=depth,
            depth_to=depth_to,
            depth_range=depth_range,
            compression=compression,
            premultiply=premultiply,
            unpremultiply=unpremultiply,
            quality=quality,
        )
    )


def preview(
    src: Source, dst: Optional[PathLike] = None, depth_range: Optional[Tuple[float, float]] = None
) -> Path:
    """Writes a PNG of colour, alpha and Z side by side (``mayaio image view``); ``dst``
    defaults to ``STEM.preview.png`` in the current folder (needed when ``src`` is
    content)."""
    if dst is None:
        if not isinstance(src, (str, os.PathLike)):
            raise TypeError("preview of content (bytes, a file object) needs dst")
        dst = Path(os.fsdecode(src)).stem + ".preview.png"
    out = Path(dst)
    _native.image_preview(src, out, depth_range)
    return out


def _alpha_index(channels: Sequence[str]) -> int:
    if not channels or channels[-1] != "A" or len(channels) < 2:
        raise ValueError("premultiplication needs colour channels and alpha")
    return len(channels) - 1


def premultiply(pixels: np.ndarray, channels: Sequence[str] = ("R", "G", "B", "A")) -> np.ndarray:
    """Colour times alpha, rounded (``round(c * a / max)``), as a new array."""
    a = _alpha_index(channels)
    top = np.iinfo(pixels.dtype).max
    wide = pixels.astype(np.uint64)
    out = wide.copy()
    out[..., :a] = (wide[..., :a] * wide[..., a : a + 1] + top // 2) // top
    return out.astype(pixels.dtype)


def unpremultiply(pixels: np.ndarray, channels: Sequence[str] = ("R", "G", "B", "A")) -> np.ndarray:
    """Colour divided by alpha, rounded and clamped (0 where alpha is 0), as a new array."""
    a = _alpha_index(channels)
    top = np.iinfo(pixels.dtype).max
    wide = pixels.astype(np.uint64)
    alpha = wide[..., a : a + 1]
    safe = np.maximum(alpha, 1)
    colour = np.minimum((wide[..., :a] * top + safe // 2) // safe, top)
    colour = np.where(alpha == 0, 0, colour)
    out = wide.copy()
    out[..., :a] = colour
    return out.astype(pixels.dtype)
