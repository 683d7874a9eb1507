"""mayaio: Maya's file formats without Maya.

Per-format modules: :mod:`mayaio.iff` (generic flib/IFF structured files),
:mod:`mayaio.image` (Maya IFF images: numpy arrays, top row first), :mod:`mayaio.anim`
(animation curves and .anim files), :mod:`mayaio.mov` (.mov channel files). Errors in
input files raise :class:`FormatError` (a :class:`ValueError`) carrying ``source``,
``offset``, ``line``, ``column``, ``expected`` and ``found``.
"""

from __future__ import annotations

import os
from typing import Any, Union

from . import _native, anim, ascii, iff, image, mov
from . import batch as batch
from . import scene as scene
from ._native import FormatError

__version__: str = _native.__version__

__all__ = ["FormatError", "__version__", "anim", "ascii", "iff", "image", "mov", "read"]
__all__ += ["batch", "scene"]


def read(path: Union[str, os.PathLike[str]]) -> Any:
    """Reads a file and returns the document for its kind (detected from its content).

    Maya ASCII scenes come back as :class:`mayaio.scene.Scene` (their statement document
    is ``scene.document`` or ``mayaio.ascii.read(path)``).
    Maya IFF images come back as :class:`mayaio.image.Image`, ``.anim`` files as
    :class:`mayaio.anim.AnimFile`, ``.mov`` files as channel arrays, and other structured
    IFF files (``.mb`` and nCache included) as :class:`mayaio.iff.File`.
    """
    kind = _native.detect_kind(path)
    readers = {
        "maya-ascii": scene.read,
        "iff": iff.read,
        "iff-image": image.read,
        "maya-binary": iff.read,
        "anim": anim.read,
        "atom": anim.read_atom,
        "mov": mov.read,
    }
    reader = readers.get(kind)
    if reader is None:
        raise FormatError(f"{os.fspath(path)}: no reader for files of kind '{kind}'")
    return reader(path)
