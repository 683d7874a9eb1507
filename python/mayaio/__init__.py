"""mayaio: Maya's file formats without Maya.

Per-format modules: :mod:`mayaio.iff` (generic flib/IFF structured files),
:mod:`mayaio.image` (Maya IFF images: numpy arrays, top row first), :mod:`mayaio.anim`
(animation curves and .anim files), :mod:`mayaio.mov` (.mov channel files). Errors in
input files raise :class:`FormatError` (a :class:`ValueError`) carrying ``source``,
``offset``, ``line``, ``column``, ``expected`` and ``found``; findings of checkers and
lenient readers are :class:`Diagnostic` objects (``severity``, ``code``, ``message``,
``file``, ``line``, ``column``, ``offset``) everywhere. The old per-module names
(``mayaio.iff.Problem``, ``mayaio.ascii.Problem``, ``mayaio.anim.Warning``) are deprecated
aliases of :class:`Diagnostic`, kept for one release.
"""

from __future__ import annotations

import io
import os
from typing import Any, Callable, Union

from . import _native, anim, ascii, iff, image, mov
from . import batch as batch
from . import scene as scene
from ._native import Diagnostic, FormatError, UnsupportedError, io_options, set_io_options
from ._types import Output, Source
from .jobs import deps, repath

__version__: str = _native.__version__

__all__ = ["Diagnostic", "FormatError", "UnsupportedError", "__version__"]
__all__ += ["anim", "ascii", "iff", "image", "mov", "read"]
__all__ += ["batch", "scene"]
__all__ += ["inflate_limits", "io_options", "set_inflate_limits", "set_io_options"]
__all__ += ["deps", "repath"]
__all__ += ["convert"]


def set_inflate_limits(
    max_inflate: Union[int, str, None] = None, max_ratio: Union[int, None] = None
) -> None:
    """Sets how much any later read may decompress (gzip, ``.Z``) or take from a source
    of unknown size (pipe, device, standard input): ``max_inflate`` bytes at most (an int,
    or a size such as ``"4GiB"``; 0 or ``"none"``: no limit; default 4 GiB) and
    ``max_ratio`` decompressed bytes per compressed byte once past 16 MiB (0: no limit;
    default 100). A limit left as None is kept. Process-wide, like the CLI's
    ``--max-inflate`` and ``--max-inflate-ratio``; a read past a limit raises
    :class:`FormatError` naming the file and the limit."""
    _native.set_inflate_limits(max_inflate, max_ratio)


def inflate_limits() -> tuple[int, int]:
    """The current ``(max_inflate, max_ratio)`` (0: no limit); see :func:`set_inflate_limits`."""
    return _native.inflate_limits()


def convert(src: Union[str, os.PathLike[str]], dst: Union[str, os.PathLike[str]]) -> dict[str, Any]:
    """Converts a Maya scene between its two forms, atomically, by the kind of ``src`` (its
    content, not its name): a Maya binary scene (``.mb``, ``.mb.gz``) is written as the Maya
    ASCII scene ``dst`` (``mayaio convert scene.mb scene.ma``), a Maya ASCII scene as the
    64-bit Maya binary scene ``dst`` (``mayaio convert scene.ma scene.mb``): the same library
    functions as the CLI, the same bytes. Returns the report: counts of what was written and
    what could not be (``.ma`` -> ``.mb``: ``skipped`` per kind with ``count``, the ``first``
    places and ``why``; ``.mb`` -> ``.ma``: ``skipped`` counts per kind and ``problems``); an
    empty ``skipped`` means nothing was left out. Pictures: :func:`mayaio.image.convert`."""
    kind, streamed = _native.sniff_kind(src)
    if streamed is not None:
        # A stream read to tell its kind cannot be read again by the converters.
        raise ValueError(f"convert reads a file, not a stream: {os.fsdecode(src)}")
    binary = kind == "maya-binary"
    out = os.fsdecode(dst).lower()
    if out.endswith((".mb", ".mb.gz") if binary else (".ma", ".ma.gz")):
        form = "binary" if binary else "ASCII"
        raise ValueError(
            f"{os.fsdecode(src)} is already a Maya {form} scene: {out} names the same form"
        )
    if binary:
        return dict(_native.scene_mb_to_ma(src, dst))
    return dict(_native.scene_ma_to_mb(src, dst))


def read(path: Source) -> Any:
    """Reads a file and returns the document for its kind (detected from its content):
    ``path`` is a file name, the file's content (bytes) or a binary file object.

    Maya ASCII scenes come back as :class:`mayaio.scene.Scene` (their statement document
    is ``scene.document`` or ``mayaio.ascii.read(path)``).
    Maya IFF images come back as :class:`mayaio.image.Image`, ``.anim`` files as
    :class:`mayaio.anim.AnimFile`, ``.mov`` files as channel arrays, and other structured
    IFF files (``.mb`` and nCache included) as :class:`mayaio.iff.File`.
    """
    if hasattr(path, "read"):
        path = path.read()  # a binary file object: read once, detect and parse the bytes
    # A stream (``pipe:``, ``-``, ``fd:N``, a FIFO) comes back read whole, by the same one
    # read that told its kind: the reader gets those bytes, under the stream's name.
    kind, streamed = _native.sniff_kind(path)
    if streamed is not None:
        named = io.BytesIO(streamed)
        named.name = os.fsdecode(path) if isinstance(path, (str, os.PathLike)) else "<stream>"
        path = named
    readers: dict[str, Callable[[Any], Any]] = {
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
        shown = os.fsdecode(path) if isinstance(path, (str, os.PathLike)) else "<bytes>"
        raise FormatError(f"{shown}: no reader for files of kind '{kind}'")
    return reader(path)


# Pipeline jobs (issue 13): semantic diff, git textconv, plug-in requirements, downgrade.
__all__ += ["diff", "downgrade", "requires", "textconv"]

_PathLike = Union[str, "os.PathLike[str]"]


def diff(a: Source, b: Source, tolerance: float = 0.0) -> dict[str, Any]:
    """Semantic diff of two scenes (.ma, .ma.gz, .mb): the report of ``mayaio diff --json``
    (nodes added/removed/renamed, matched by UUID first; attribute values with old and new
    values, numbers equal within ``tolerance``; connections, relationships, references,
    requires, fileInfo). The scenes are the same when every list in it is empty."""
    return _native.diff(a, b, tolerance)


def textconv(path: Source) -> str:
    """The scene as the stable, line-oriented text of ``mayaio textconv`` (for git)."""
    return _native.textconv(path)


def requires(
    path: Source,
    remove: Union[list[str], None] = None,
    force: bool = False,
    remove_dead: bool = False,
    output: Union[Output, None] = None,
    in_place: bool = False,
) -> dict[str, Any]:
    """Each ``requires`` of the scene, the node and data types it declares and the nodes
    that use it (``mayaio requires --json``). ``remove``: plug-ins whose requirement goes
    (refused while nodes use one, unless ``force``, which deletes those nodes too);
    ``remove_dead``: mental ray, Turtle ... leftovers. Edits are written only to
    ``output`` or, with ``in_place``, over the input (atomically)."""
    return _native.requires(path, remove or [], force, remove_dead, output, in_place)


def downgrade(
    path: Source,
    to: str,
    output: Union[Output, None] = None,
    in_place: bool = False,
) -> dict[str, Any]:
    """Makes the scene one Maya ``to`` opens (``mayaio downgrade --json``): header,
    ``requires maya``, fileInfo, and every construct that version does not know, removed
    or reported with the source of the fact. Written only to ``output`` or in place."""
    return _native.downgrade(path, to, output, in_place)


__all__ += ["check_rules"]


def check_rules(path: Source, rules: Union[str, os.PathLike]) -> list[dict[str, Any]]:
    """Studio rules (a TOML rule file, docs/rules.md) over one scene: the findings
    ``mayaio check --rules RULES --json`` lists under ``rules`` (each with ``rule``,
    ``kind``, ``severity``, ``file``, ``node``, ``plug``, ``line``, ``message``). A finding
    of severity ``error`` is what makes ``mayaio check`` exit 1."""
    return _native.check_rules(path, os.fspath(rules))


__all__ += ["audit", "clean"]


def audit(
    source: Any,
    *,
    name: Union[str, None] = None,
    rules: Union[list[Union[str, os.PathLike]], None] = None,
    follow_references: bool = True,
) -> dict[str, Any]:
    """Security audit of a scene or script: a path (.ma, .ma.gz, .mb, .mel, .py), its
    content as bytes or a binary file object (``name`` picks the kind by its extension;
    the file object's name, else ``.ma``, by default) or a
    :class:`mayaio.scene.Scene`. Returns the record of ``mayaio audit --json``
    (docs/audit.md): ``verdict`` (``clean``, ``notice``, ``suspicious``, ``infected``),
    ``families``, ``findings`` (node, attribute, line/column or byte offset, trigger,
    language, sinks, evidence, rule id) and followed ``references``. Nothing is run.
    ``rules``: studio rule files added to the built-in pack."""
    paths = [os.fspath(r) for r in rules] if rules is not None else None
    return _native.audit_source(source, name=name, rules=paths, follow_references=follow_references)


def clean(
    path: Source,
    *,
    in_place: bool = False,
    output: Union[Output, None] = None,
    backup_dir: Union[str, os.PathLike, None] = None,
    neutralize: bool = False,
    approve: Union[list[str], None] = None,
    rules: Union[list[Union[str, os.PathLike]], None] = None,
) -> dict[str, Any]:
    """Removes what :func:`audit` found (a known family's nodes and everything referring
    to them); report only unless ``in_place`` (backup in ``_virus/`` beside the file, or
    ``backup_dir``) or ``output`` (a path or a binary file object). ``path`` is a file,
    the scene's bytes or a binary file object. ``approve``: SHA-256s the file must match.
    Returns the record of ``mayaio clean --json``."""
    paths = [os.fspath(r) for r in rules] if rules is not None else None
    return _native.clean_file(
        path,
        in_place=in_place,
        output=output,
        backup_dir=os.fspath(backup_dir) if backup_dir is not None else None,
        neutralize=neutralize,
        approve=approve,
        rules=paths,
    )
