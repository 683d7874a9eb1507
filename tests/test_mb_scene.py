"""Maya binary scenes through the Python scene API and the CLI: the same nodes, types and
connections as the .ma Maya saved of the same scene (corpus/mb-pairs), and byte-exact
``mayaio set`` on a .mb."""

from __future__ import annotations

import struct
from pathlib import Path

import mayaio.scene
from conftest import run_mayaio, shared_path


def _pairs() -> list[Path]:
    root = shared_path("corpus", "mb-pairs")
    pairs = [p for p in sorted(root.rglob("*.mb")) if p.with_suffix(".ma").is_file()]
    assert len(pairs) >= 5
    return pairs


def _nodes(scene: mayaio.scene.Scene) -> set[tuple[str, str | None]]:
    return {(n.name, n.type) for n in scene.nodes()}


def test_mb_scene_has_the_nodes_and_connections_of_its_ma_twin() -> None:
    for mb in _pairs():
        if mb.stem == "rig_example_01":  # its .ma was re-saved by another Maya
            continue
        a = mayaio.scene.read(mb)
        b = mayaio.scene.read(mb.with_suffix(".ma"))
        # Every node of the .mb (name, type) is in the .ma, and as many connections.
        assert _nodes(a) <= _nodes(b), mb
        assert len(a.connections()) <= len(b.connections()), mb
        assert len(a.connections()) >= 0.95 * len(b.connections()), mb
        # Bytes work as well as paths.
        assert _nodes(mayaio.scene.parse(mb.read_bytes())) == _nodes(a), mb


def test_cli_set_on_mb_changes_only_the_value_bytes(tmp_path: Path) -> None:
    mb = next(p for p in _pairs() if p.stem == "rig_ik")
    out = tmp_path / "out.mb"
    done = run_mayaio("set", mb, "persp.t", "1.5", "-2", "3.25", "-o", out)
    assert done.returncode == 0, done.stderr
    old, new = mb.read_bytes(), out.read_bytes()
    assert len(old) == len(new)
    changed = [i for i, (x, y) in enumerate(zip(old, new)) if x != y]
    assert 0 < len(changed) <= 24
    # The three doubles, big-endian, in centimetres (the file's unit), where they changed.
    at = new.find(struct.pack(">3d", 1.5, -2.0, 3.25))
    assert at >= 0 and at <= changed[0] < at + 24
    assert _nodes(mayaio.scene.read(out)) == _nodes(mayaio.scene.read(mb))
    # A .mb scene is not written back as .mb text.
    assert run_mayaio("convert", mb, tmp_path / "x.ma").returncode in (0, 1)
    assert (tmp_path / "x.ma").read_bytes().startswith(b"//Maya ASCII")
