"""mayaio: Maya's file formats without Maya.

Per-format modules: :mod:`mayaio.iff` (generic flib/IFF structured files),
:mod:`mayaio.image` (Maya IFF images: numpy arrays, top row first). Errors in
input files raise :class:`FormatError` (a :class:`ValueError`) carrying ``source``,
``offset``, ``line``, ``column``, ``expected`` and ``found``.
"""

from __future__ import annotations

from . import _native, image
from ._native import FormatError

__version__: str = _native.__version__

__all__ = ["FormatError", "__version__", "image"]
