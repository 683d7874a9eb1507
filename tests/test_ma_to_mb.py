"""`mayaio convert scene.ma scene.mb` and `mayaio.convert`: one library function, the same
bytes from both faces."""

from __future__ import annotations

from pathlib import Path

import mayaio
from conftest import run_mayaio

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def test_python_and_cli_write_the_same_mb(tmp_path: Path) -> None:
    src = EXAMPLES / "prop.ma"
    ours = tmp_path / "py.mb"
    cli = tmp_path / "cli.mb"
    report = mayaio.convert(src, ours)
    r = run_mayaio("convert", src, cli)
    assert r.returncode == (1 if report["skipped"] else 0), r.stderr
    assert ours.read_bytes() == cli.read_bytes()
    assert ours.read_bytes()[:4] == b"FOR8"
    assert report["nodes"] == 2 and report["width"] == "FOR8"
    for kind, s in report["skipped"].items():
        assert s["count"] >= 1 and s["first"] and s["why"], kind
        assert kind.encode() in r.stderr or s["why"].encode() in r.stderr
    scene = mayaio.scene.read(ours)
    assert [n.name for n in scene.nodes()][:2] == ["crate", "crateShape"]
    assert list(scene["crate"]["translate"]) == [0, 0.5, 0]


def test_convert_refuses_the_same_form(tmp_path: Path) -> None:
    src = tmp_path / "a.mb"
    mayaio.convert(EXAMPLES / "prop.ma", src)
    for a, b in [(src, tmp_path / "b.mb"), (EXAMPLES / "prop.ma", tmp_path / "c.ma")]:
        try:
            mayaio.convert(a, b)
        except ValueError as e:
            assert "already a Maya" in str(e)
        else:
            raise AssertionError(f"{a} -> {b} was accepted")
        assert not b.exists()


def test_python_and_cli_convert_mb_to_the_same_ma(tmp_path: Path) -> None:
    mb = tmp_path / "a.mb"
    mayaio.convert(EXAMPLES / "prop.ma", mb)
    ours, cli = tmp_path / "py.ma", tmp_path / "cli.ma"
    report = mayaio.convert(mb, ours)
    r = run_mayaio("convert", mb, cli)
    assert r.returncode == 0, r.stderr
    assert report["nodes"] >= 2 and not report["skipped"] and not report["problems"]
    # The same library function: the same text but the file name it writes in its header.
    assert ours.read_bytes().replace(b"py.ma", b"cli.ma") == cli.read_bytes()
    scene = mayaio.scene.read(ours)
    assert list(scene["crate"]["translate"]) == [0, 0.5, 0]
