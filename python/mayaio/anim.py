"""Animation curves, ``.anim`` and ATOM files, evaluated exactly as Maya does (AnimX's rules).

>>> import mayaio.anim
>>> f = mayaio.anim.read("walk.anim")               # strict; lenient=True for exporters
>>> f.time_unit, list(f.curves)
('film', ['hips.translateY', 'hips.rotateZ'])
>>> ty = f.curves["hips.translateY"]
>>> ty.evaluate(np.arange(1, 25) / 24.0)            # seconds in, internal units (cm) out
>>> f.evaluate("hips.rotateZ", np.arange(1, 25))    # frames in, degrees out (file units)

Curves are built from keys (times in seconds, values in internal units: cm, radians)::

    c = mayaio.anim.Curve(
        keys=[
            {"time": 0.0, "value": 0.0, "in_type": "auto", "out_type": "auto"},
            {"time": 1.0, "value": 5.0, "type": "fixed",
             "in_tangent": (1.0, 0.0), "out_tangent": (1.0, 0.0)},
        ],
        weighted=False, pre_infinity="constant", post_infinity="cycle",
    )
    mayaio.anim.write("out.anim", {"ball.translateY": c}, time_unit="ntsc")

Tangent vectors are ``(x, y)`` in seconds and internal units, three times the Bezier
handle offsets; only fixed tangents are authored, every other type is computed from the
neighbouring keys (``Curve.in_tangents`` / ``out_tangents`` show the result). Curves read
from scenes use the tangent vectors Maya stored beside computed types until they are
edited (see :func:`from_scene`).

ATOM files (atomImportExport) keep curves with their nodes, static and baked values::

    a = mayaio.anim.read_atom("jump.atom")
    a.curves                             # [("rig:IKLeg_R.translateY", Curve), ...]
    anim, skipped = a.to_anim()          # an AnimFile; what has no .anim form, and why
    atom, skipped = mayaio.anim.AtomFile.from_anim(anim)
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Iterable, Mapping
from typing import Any, NamedTuple, Optional, Union, get_args

from . import _native
from ._native import AnimFile, AnimHeader, AtomFile, Curve, Diagnostic, Entry
from ._types import Infinity, Source, TangentType

#: Deprecated alias of :class:`mayaio.Diagnostic` (one release; it shadowed the builtin
#: ``Warning``, so it is not in ``__all__``).
Warning = Diagnostic

Curves = Union[AnimFile, Mapping[str, Curve], Iterable[tuple[str, Curve]]]

__all__ = [
    "AnimFile",
    "AnimHeader",
    "AtomFile",
    "Curve",
    "Diagnostic",
    "Entry",
    "SceneCurve",
    "from_json",
    "from_scene",
    "read",
    "read_atom",
    "to_bytes",
    "write",
]

TANGENT_TYPES: tuple[str, ...] = get_args(TangentType)
INFINITY_TYPES: tuple[str, ...] = get_args(Infinity)


def read(source: Source, *, lenient: bool = False) -> AnimFile:
    """Reads an ``.anim`` file (path, logical name such as ``name.gz``, or bytes).

    Strict by default: anything off the format raises :class:`mayaio.FormatError` with
    its line and column. ``lenient=True`` accepts what exporters write and lists each
    deviation in :attr:`AnimFile.warnings`.
    """
    return _native.anim_read(source, lenient=lenient)


def read_atom(source: Source, *, lenient: bool = False) -> AtomFile:
    """Reads an ATOM file (``.atom``: path, logical name, or bytes).

    Strict by default (anything off the format raises :class:`mayaio.FormatError` with its
    line and column); ``lenient=True`` reads on and lists each deviation in
    :attr:`AtomFile.warnings`. Every node block and entry is kept, in file order.
    """
    return _native.atom_read(source, lenient=lenient)


def from_json(source: Union[str, Source]) -> AnimFile:
    """Reads mayaio's JSON form (text, a path, or bytes) back into an :class:`AnimFile`."""
    return _native.anim_from_json(source)


def _as_file(
    curves: Curves,
    time_unit: str,
    linear_unit: str,
    angular_unit: str,
    anim_version: str,
    maya_version: str,
) -> AnimFile:
    if isinstance(curves, AnimFile):
        return curves
    return AnimFile(
        curves,
        time_unit=time_unit,
        linear_unit=linear_unit,
        angular_unit=angular_unit,
        anim_version=anim_version,
        maya_version=maya_version,
    )


def write(
    target: Union[str, os.PathLike[str]],
    curves: Curves,
    *,
    time_unit: str = "film",
    linear_unit: str = "cm",
    angular_unit: str = "deg",
    anim_version: str = "1.1",
    maya_version: str = "2024",
) -> None:
    """Writes curves as an ``.anim`` file Maya's importer reads (atomically).

    ``curves`` is an :class:`AnimFile`, or ``{channel: Curve}`` / ``[(channel, Curve)]``
    with channels named ``node.attribute``; the units say what the file is written in
    (curves themselves are always seconds and internal units).
    """
    _as_file(curves, time_unit, linear_unit, angular_unit, anim_version, maya_version).write(target)


def to_bytes(
    curves: Curves,
    *,
    time_unit: str = "film",
    linear_unit: str = "cm",
    angular_unit: str = "deg",
    anim_version: str = "1.1",
    maya_version: str = "2024",
) -> bytes:
    """Like :func:`write`, into memory."""
    return _as_file(
        curves, time_unit, linear_unit, angular_unit, anim_version, maya_version
    ).to_bytes()


class DrivenPlug(NamedTuple):
    """An attribute an animCurve drives."""

    plug: str
    """``node.attr`` as the scene's connectAttr writes it (``pCube1.tx``)."""
    channel: str
    """``node.leaf`` with the attribute's long name (``pCube1.translateX``)."""
    node: str
    attribute: str
    """Full long attribute name (``translate.translateX``)."""
    leaf: str
    connected: str
    """The plug the connectAttr names (a reference's placeholder for referenced nodes)."""


class SceneCurve(NamedTuple):
    """An animCurve node of a scene: its curve (seconds, internal units) and what it drives."""

    name: str
    node_type: str
    curve: Curve
    driven: list[DrivenPlug]
    input: Optional[str]
    """The plug feeding ``.input`` (set-driven keys), or ``None``."""
    units: dict[str, str]
    """The scene units ``.ktv`` is written in (``time``, ``linear``, ``angular``)."""
    warnings: tuple[str, ...] = ()
    """What is not evaluated as Maya wrote it (tangent type codes no Maya version
    documents); each is also issued with :func:`warnings.warn`."""


def from_scene(source: Union[Source, Any]) -> list[SceneCurve]:
    """The animCurve nodes of a Maya ASCII scene, with the plugs each one drives.

    ``source`` is a path (``.ma`` or ``.ma.gz``), bytes, or an object with ``to_bytes()``
    such as :class:`mayaio.ascii.Document`. Curves driving nodes of references are
    followed through the reference's placeholder edits to the referenced plug.
    """
    if not isinstance(source, (str, bytes, bytearray, memoryview, os.PathLike)) and hasattr(
        source, "to_bytes"
    ):
        source = bytes(source.to_bytes())
    out = []
    for d in _native.anim_scene_curves(source):
        driven = [DrivenPlug(**p) for p in d["driven"]]
        out.append(
            SceneCurve(
                name=d["name"],
                node_type=d["node_type"],
                curve=d["curve"],
                driven=driven,
                input=d["input"],
                units=d["units"],
                warnings=tuple(d["warnings"]),
            )
        )
        for w in d["warnings"]:
            warnings.warn(f"{d['name']}: {w}", stacklevel=2)
    return out
