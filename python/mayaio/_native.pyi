"""Type stubs for the native extension ``mayaio._native``."""

from typing import Optional

__version__: str

class FormatError(ValueError):
    source: Optional[str]
    offset: int
    line: Optional[int]
    column: Optional[int]
    expected: Optional[str]
    found: Optional[str]

def run_cli(args: list[str]) -> int: ...

# --- mayaio.image -------------------------------------------------------------------------
# Arrays are top-down: pixels H x W x C (uint8/uint16), depth H x W float32.

from typing import Any, Tuple, Union  # noqa: E402

import numpy as np  # noqa: E402

class ImageFile:
    @property
    def name(self) -> str: ...
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    def info(self) -> dict[str, Any]: ...
    def read(
        self,
        *,
        threads: Optional[int] = ...,
        region: Optional[Tuple[int, int, int, int]] = ...,
        zoom: Optional[str] = ...,
        lut: Optional[np.ndarray] = ...,
        colour: bool = ...,
        depth: bool = ...,
    ) -> Tuple[Optional[np.ndarray], Optional[np.ndarray]]: ...
    def bands(self) -> list[Tuple[int, int]]: ...
    def tiles(self, kind: str) -> list[dict[str, Any]]: ...
    def read_tile(
        self, kind: str, index: int
    ) -> Tuple[Optional[np.ndarray], Optional[np.ndarray], Tuple[int, int, int, int]]: ...
    def pixel(self, x: int, y: int) -> dict[str, Any]: ...
    def depth_stats(self) -> Optional[dict[str, Any]]: ...
    def set_oiio_alpha_fix(self, on: bool) -> bool: ...

def image_open(source: Union[str, bytes]) -> ImageFile: ...
def image_read(
    source: Union[str, bytes],
    *,
    threads: Optional[int] = ...,
    region: Optional[Tuple[int, int, int, int]] = ...,
    zoom: Optional[str] = ...,
    lut: Optional[np.ndarray] = ...,
    colour: bool = ...,
    depth: bool = ...,
) -> Tuple[Optional[np.ndarray], Optional[np.ndarray], dict[str, Any]]: ...
def image_write(
    dest: Optional[str],
    pixels: Optional[np.ndarray] = ...,
    depth: Optional[np.ndarray] = ...,
    *,
    channels: Optional[str] = ...,
    compression: str = ...,
    metadata: Optional[str] = ...,
    tile_size: int = ...,
    aspect: Tuple[int, int] = ...,
    origin: Tuple[int, int] = ...,
    threads: Optional[int] = ...,
) -> Optional[bytes]: ...
def image_convert(
    src: str,
    dst: str,
    *,
    format: Optional[str] = ...,
    bits: Optional[int] = ...,
    depth: str = ...,
    depth_to: Optional[str] = ...,
    depth_range: Optional[Tuple[float, float]] = ...,
    compression: str = ...,
    premultiply: bool = ...,
    unpremultiply: bool = ...,
    quality: int = ...,
) -> dict[str, Any]: ...
def image_preview(
    src: str, dest: str, depth_range: Optional[Tuple[float, float]] = ...
) -> None: ...
