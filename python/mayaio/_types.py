"""Types shared by the modules of :mod:`mayaio` (for annotations; nothing here runs)."""

from __future__ import annotations

import os
from typing import IO, Literal, Union

#: A file name: ``str`` (logical names such as ``name.gz``, ``-`` or, once enabled with
#: :func:`mayaio.set_io_options`, ``pipe:cmd``) or ``os.PathLike``. Names that are not
#: UTF-8 come as surrogate-escaped ``str`` (what ``os.fsdecode`` gives) and are read as
#: plain files.
PathLike = Union[str, "os.PathLike[str]"]

#: What every reader takes: a file name (:data:`PathLike`, or an ``os.PathLike`` whose
#: path is bytes), the file's content (``bytes``, ``bytearray``, ``memoryview``) or a
#: binary file object (``io.BytesIO``, ``open(path, "rb")``; read to its end).
Source = Union[
    str, "os.PathLike[str]", "os.PathLike[bytes]", bytes, bytearray, memoryview, IO[bytes]
]

#: Where a job function (``requires``, ``downgrade``, ``clean``, ``repath``) writes: a
#: path (``str``, ``os.PathLike``, or ``bytes`` naming a file, as ``open()`` takes them) or
#: a binary file object (its ``write()`` gets the bytes).
Output = Union[str, "os.PathLike[str]", "os.PathLike[bytes]", bytes, IO[bytes]]

# The words every mode and kind string can be (what the native functions accept/return).
Severity = Literal["info", "warning", "error"]
TangentType = Literal[
    "fixed",
    "linear",
    "flat",
    "step",
    "stepnext",
    "slow",
    "fast",
    "spline",
    "clamped",
    "plateau",
    "auto",
    "automix",
    "autoease",
    "autocustom",
]
Infinity = Literal["constant", "linear", "cycle", "cycleRelative", "oscillate"]
CurveInput = Literal["time", "unitless"]
CurveOutput = Literal["linear", "angular", "time", "unitless"]
FileKind = Literal[
    "maya-ascii", "maya-binary", "iff-image", "iff", "image", "anim", "atom", "mov", "unknown"
]
ArgKind = Literal["string", "concat", "number", "word", "group", "braces"]
TileKind = Literal["colour", "color", "rgba", "depth", "z", "zbuf"]
Compression = Literal["rle", "none"]
ImageFormat = Literal[
    "iff", "maya", "png", "tif", "tiff", "exr", "ppm", "pnm", "pgm", "jpg", "jpeg"
]
DepthOutput = Literal["keep", "picture", "drop"]
References = Literal["none", "loaded", "all"]
Direction = Literal[
    "both",
    "upstream",
    "in",
    "incoming",
    "inputs",
    "downstream",
    "out",
    "outgoing",
    "outputs",
]
Origin = Literal["created", "default", "referenced", "unloaded", "unknown"]
ReferenceStatus = Literal[
    "not-loaded",
    "deferred",
    "loaded",
    "missing",
    "cycle",
    "binary",
    "unsupported",
    "too-deep",
    "failed",
    "refused",
]
GroupKind = Literal["FORM", "CAT", "LIST", "PROP"]
EntryKind = Literal["anim", "placeholder", "static", "cached"]
AtomNodeKind = Literal["dagNode", "shape", "node", "animLayer"]
