"""The Maya ASCII scene model: nodes, DAG, connections, references, typed values, meshes
and semantic edits, without Maya and without running any scene code.

``mayaio.read("shot.ma")`` (or :func:`read` here, with reference loading options) gives a
:class:`Scene`::

    scene = mayaio.read("shot.ma")
    for mesh in scene.nodes(type="mesh"):
        m = mesh.mesh()                      # numpy points (N, 3), face-vertex arrays
    cube = scene["pCube1"]                   # "|grp|pCube1", "ns:pCube1", ":pCube1" too
    cube["translate"], cube.attr("t")        # (x, y, z) in the file's units
    cube.world_matrix                        # numpy 4x4 (row vectors, cm and radians)
    scene.connections(cube, direction="upstream")
    scene.set_attr(cube, "t", (1.0, 2.0, 3.0))
    scene.write("shot_edited.ma")            # atomic; untouched bytes stay identical

Values come out typed: ``bool`` / ``int`` / ``float`` / ``str`` for scalars, tuples for
numeric compounds, numpy arrays for bulk data (typed arrays, element ranges such as
``.vt[0:7]``, matrices as 4x4) and dicts for structured data (``polyFaces``,
``nurbsCurve`` ...). The lossless statement document is :attr:`Scene.document` (a
snapshot of the current bytes) or :func:`mayaio.ascii.read`.
"""

from __future__ import annotations

import os
from typing import Iterator, Mapping, Optional, Sequence

from . import _native
from . import ascii as _ascii
from ._native import SceneAttribute as Attribute
from ._native import SceneConnection as Connection
from ._native import SceneEditReport as EditReport
from ._native import SceneMesh as Mesh
from ._native import SceneNode as Node
from ._native import SceneReference as Reference
from ._native import SceneRequirement as Requirement
from ._native import SceneScene as Scene
from ._native import SceneScriptNode as ScriptNode
from ._native import SceneUnits as Units
from ._native import SceneUvSet as UvSet
from ._types import PathLike, References, Source

__all__ = [
    "Attribute",
    "Connection",
    "EditReport",
    "Mesh",
    "Node",
    "Reference",
    "Requirement",
    "Scene",
    "ScriptNode",
    "Units",
    "UvSet",
    "document",
    "iter_nodes",
    "parse",
    "read",
]


def read(
    path: Source,
    *,
    references: References = "none",
    search_paths: Sequence[PathLike] = (),
    root_mappings: Sequence[str] = (),
    variables: Optional[Mapping[str, str]] = None,
    schema_files: Sequence[PathLike] = (),
    lenient: bool = False,
    threads: int = 0,
    no_env: bool = False,
    allow_env: Sequence[str] = (),
    confine: Sequence[PathLike] = (),
    untrusted: bool = False,
) -> Scene:
    """Reads a .ma (or .ma.gz) file into a :class:`Scene` (the GIL is released meanwhile).

    ``references``: ``"none"`` lists them without reading (the default), ``"loaded"``
    reads those Maya loads on open (not deferred ones), ``"all"`` reads every one;
    referenced .ma and .mb files are read recursively and their nodes are addressable through
    their namespace. Paths resolve relative to the referencing file, then in
    ``search_paths``; ``root_mappings`` (``"C:/proj=/mnt/proj"``) rewrite path roots and
    ``variables`` give ``$VAR`` / ``%VAR%`` values before the environment.
    ``no_env`` keeps the environment out of reference paths (only ``variables``), and
    ``allow_env`` names the only variables read from it; ``confine`` lists the folders
    references may resolve into (others are refused, reported in
    :attr:`Reference.status`, never opened); ``untrusted`` is the preset for files from
    strangers: ``no_env`` and references confined to the scene's folder, the search
    paths and ``confine``. ``schema_files`` add attribute definitions (studio node
    types) to the built-in schema that types values. ``lenient`` keeps a broken file end
    (see :func:`mayaio.ascii.read`).

    A :class:`Scene` may be shared by threads: calls are serialised (reads share the
    scene, an edit has it alone; a busy scene is waited for with the GIL released).
    """
    return _native.read_scene(
        path,
        references=references,
        search_paths=[os.fspath(p) for p in search_paths],
        root_mappings=list(root_mappings),
        variables=dict(variables) if variables is not None else None,
        schema_files=[os.fspath(p) for p in schema_files],
        lenient=lenient,
        threads=threads,
        no_env=no_env,
        allow_env=list(allow_env),
        confine=[os.fspath(p) for p in confine],
        untrusted=untrusted,
    )


def parse(data: bytes, *, lenient: bool = False, threads: int = 0) -> Scene:
    """Parses .ma bytes into a :class:`Scene` (references listed, not loaded)."""
    return Scene.parse(bytes(data), lenient=lenient, threads=threads)


def document(scene: Scene) -> _ascii.Document:
    """The lossless statement document of the scene's current bytes (a snapshot: edits
    to it do not change the scene)."""
    return _ascii.parse(scene.to_bytes())


def iter_nodes(scene: Scene, type: Optional[str] = None) -> Iterator[Node]:
    """The scene's nodes (of one type), as an iterator."""
    return iter(scene.nodes(type=type))
