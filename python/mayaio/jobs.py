"""Pipeline jobs: the files a scene needs (:func:`deps`) and path rewriting
(:func:`repath`). Thin, typed faces over the library's ``jobs`` module: the same records
``mayaio deps --json`` and ``mayaio repath --json`` print."""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Any, Optional, Sequence, Union

from . import _native
from ._types import Output, Source

_PathLike = Union[str, "os.PathLike[str]"]

__all__ = ["Dependency", "DepsReport", "RepathChange", "RepathReport", "deps", "repath"]


@dataclass(frozen=True)
class Dependency:
    """One file (sequence, tile set, directory) a scene needs."""

    node: str
    node_type: Optional[str]
    attr: str
    plug: str
    kind: str
    origin: str
    written: str
    pattern: Optional[str]
    resolved: list[str]
    exists: bool
    rule: Optional[str]
    tried: list[str]
    frames: Optional[list[int]]
    tiles: Optional[list[str]]
    sidecars: list[str]
    directory: bool
    namespace: Optional[str]
    deferred: bool
    level: int
    element: Optional[int]
    line: int
    error: Optional[str]

    @property
    def missing(self) -> bool:
        """Not found (review items are never missing: they are listed to look at)."""
        return not self.exists and self.origin != "review"


@dataclass(frozen=True)
class DepsReport:
    file: str
    format: str
    dependencies: list[Dependency]
    missing: int
    warnings: list[str]
    asset_references_yaml: str = field(repr=False, default="")


@dataclass(frozen=True)
class RepathChange:
    node: str
    node_type: Optional[str]
    attr: str
    plug: str
    kind: str
    origin: str
    line: int
    before: str
    after: str


@dataclass(frozen=True)
class RepathReport:
    file: str
    format: str
    changes: list[RepathChange]
    unchanged: int
    review: list[dict[str, Any]]
    sha256_before: str
    sha256_after: str
    warnings: list[str]
    #: ``.mb``: entries of the header's ``INCL`` chunks (the file's reference list)
    #: rewritten with the references they name.
    include_entries: int = 0
    #: The new bytes (when neither ``output`` nor ``in_place`` was given).
    data: Optional[bytes] = field(repr=False, default=None)


def deps(
    source: Source,
    project: Optional[_PathLike] = None,
    *,
    sidecars: bool = False,
    missing_only: bool = False,
    registry: Sequence[_PathLike] = (),
    variables: Optional[dict[str, str]] = None,
    map_root: Sequence[str] = (),
    no_environment: bool = False,
) -> DepsReport:
    """Every external file a scene (a path, its bytes or a binary file object; .ma,
    .ma.gz, .mb) needs, resolved:
    tokens (frames, UDIM tiles) expanded, ``project`` (a Maya project directory, its
    workspace.mel rules) for project-relative paths, ``variables`` before the
    environment. The report's ``asset_references_yaml`` is the Deadline Cloud
    job-bundle file."""
    text, yaml = _native.jobs_deps(
        source,
        project=os.fspath(project) if project is not None else None,
        sidecars=sidecars,
        missing_only=missing_only,
        registry=[os.fspath(r) for r in registry],
        variables=sorted((variables or {}).items()),
        map_root=list(map_root),
        no_environment=no_environment,
    )
    raw = json.loads(text)
    return DepsReport(
        file=raw["file"],
        format=raw["format"],
        dependencies=[Dependency(**d) for d in raw["dependencies"]],
        missing=raw["missing"],
        warnings=raw["warnings"],
        asset_references_yaml=yaml,
    )


def repath(
    source: Source,
    maps: Sequence[str] = (),
    *,
    rules: Sequence[Union[str, dict[str, Any], list[Any]]] = (),
    output: Optional[Output] = None,
    in_place: bool = False,
    registry: Sequence[_PathLike] = (),
) -> RepathReport:
    """Rewrites the registry's path values (and reference paths) of a scene by ``maps``
    (``"SRC=DST"``) and ``rules`` (OpenJD / Deadline Cloud path-mapping JSON text or
    objects, regex rules). ``source`` is a path, the scene's bytes or a binary file object;
    ``output`` a path or a binary file object. Without ``output`` or ``in_place`` nothing
    is written and the new bytes are in the report's ``data``."""
    texts = [r if isinstance(r, str) else json.dumps(r) for r in rules]
    text, data = _native.jobs_repath(
        source,
        maps=list(maps),
        rules_json=texts,
        output=output,
        in_place=in_place,
        registry=[os.fspath(r) for r in registry],
    )
    raw = json.loads(text)
    return RepathReport(
        file=raw["file"],
        format=raw["format"],
        changes=[RepathChange(**c) for c in raw["changes"]],
        unchanged=raw["unchanged"],
        review=raw["review"],
        sha256_before=raw["sha256_before"],
        sha256_after=raw["sha256_after"],
        warnings=raw["warnings"],
        include_entries=raw.get("include_entries", 0),
        data=data,
    )
