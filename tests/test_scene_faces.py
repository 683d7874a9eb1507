"""One edit, every face: ``mayaio set`` (the CLI), ``Scene.set_attr`` and ``node[...] =``
(Python) write the same bytes over corpus scenes and hand-written ones, with enum labels,
units, booleans and arrays typed the same way (the Rust side of the comparison, the library
against the CLI binary, is crates/mayaio-cli/tests/set_faces.rs). Also the scene API
items of issue 15: header edits, long and short names, code-page names, long strings."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from conftest import run_mayaio, shared_path
from mayaio import scene as mscene

# (attribute, CLI words, Python value, internal units)
EDITS: list[tuple[str, list[str], Any, bool]] = [
    ("ro", ["xzy"], "xzy", False),
    ("rotateOrder", ["2"], 2, False),
    ("t", ["1", "2.5", "-3"], (1, 2.5, -3), False),
    ("v", ["off"], False, False),
    ("rx", ["1.5707963267948966"], 1.5707963267948966, True),
    ("sx", ["0.25"], 0.25, False),
]


def sample_scenes() -> list[Path]:
    files = sorted(shared_path("corpus", "ma").rglob("*.ma"))
    small = [f for f in files if 2_000 < f.stat().st_size < 400_000]
    assert len(small) >= 20
    return small[:: max(1, len(small) // 12)][:12]


def a_transform(scene: mscene.Scene) -> str | None:
    for n in scene.nodes(type="transform"):
        if n.origin == "created" and not n.is_locked:
            return n.path
    return None


def cli_bytes(src: Path, out: Path, plug: str, words: list[str], internal: bool) -> bytes:
    args = ["set", src, plug, *words, "-o", out]
    if internal:
        args.append("--internal")
    r = run_mayaio(*args)
    assert r.returncode == 0, r.stderr.decode()
    return out.read_bytes()


def test_the_same_edit_writes_the_same_bytes_on_every_face(tmp_path: Path) -> None:
    compared = 0
    for src in sample_scenes():
        node = a_transform(mscene.read(src))
        if node is None:
            continue
        for attr, words, value, internal in EDITS:
            out = tmp_path / "cli.ma"
            by_cli = cli_bytes(src, out, f"{node}.{attr}", words, internal)
            s = mscene.read(src)
            s.set_attr(node, attr, value, internal=internal)
            assert s.to_bytes() == by_cli, (src, attr)
            if not internal:
                s = mscene.read(src)
                s[node][attr] = value
                assert s.to_bytes() == by_cli, (src, attr)
            compared += 1
    assert compared >= 30


FIXTURE = (
    "//Maya ASCII 2022 scene\n"
    'requires maya "2022";\n'
    "currentUnit -l centimeter -a degree -t film;\n"
    'createNode transform -n "box";\n'
    '\tsetAttr ".t" -type "double3" 1 2 3 ;\n'
    'createNode imagePlane -n "imagePlaneShape1";\n'
    '\tsetAttr ".imn" -type "string" "plate.exr";\n'
    'createNode mesh -n "boxShape" -p "box";\n'
    '\taddAttr -ci true -sn "ws" -ln "weights" -dt "doubleArray";\n'
    '\taddAttr -ci true -sn "tags" -ln "tags" -dt "stringArray";\n'
)


@pytest.mark.parametrize(
    ("plug", "words", "value"),
    [
        ("boxShape.ws", ["3", "0.5", "0.25", "0.125"], [0.5, 0.25, 0.125]),
        ("boxShape.weights", ["0.5", "0.25"], (0.5, 0.25)),
        ("boxShape.tags", ["2", "a b", "c"], ["a b", "c"]),
        ("imagePlaneShape1.imageName", ["x" * 2500], "x" * 2500),
        ("box.translate", ["4", "5", "6"], (4, 5, 6)),
    ],
)
def test_arrays_strings_and_compounds_agree(
    tmp_path: Path, plug: str, words: list[str], value: Any
) -> None:
    src = tmp_path / "f.ma"
    src.write_text(FIXTURE)
    by_cli = cli_bytes(src, tmp_path / "o.ma", plug, words, False)
    node, attr = plug.split(".")
    s = mscene.read(src)
    s.set_attr(node, attr, value)
    assert s.to_bytes() == by_cli
    # One statement added, or the file's own replaced (imageName, translate) - never a
    # value wrapped onto a second line, as Maya never wraps a string value.
    n = len(FIXTURE.splitlines())
    assert len(by_cli.splitlines()) in (n, n + 1)
    if isinstance(value, str):
        assert any(line.endswith(b'"' + value.encode() + b'";') for line in by_cli.splitlines())


def test_wrong_values_fail_the_same_everywhere(tmp_path: Path) -> None:
    src = tmp_path / "f.ma"
    src.write_text(FIXTURE)
    for attr, words, value in [
        ("ro", ["xyzw"], "xyzw"),
        ("t", ["1", "2"], (1, 2)),
        ("tx", ["nan"], float("nan")),
    ]:
        r = run_mayaio("set", src, f"box.{attr}", *words, "-o", tmp_path / "o.ma")
        assert r.returncode == 2, (attr, r.stderr)
        s = mscene.read(src)
        with pytest.raises(ValueError):
            s.set_attr("box", attr, value)
        assert s.to_bytes() == src.read_bytes()


def test_long_and_short_names_resolve_the_same(tmp_path: Path) -> None:
    src = tmp_path / "f.ma"
    src.write_text(FIXTURE)
    s = mscene.read(src)
    plane = s["imagePlaneShape1"]
    assert plane["imageName"] == plane["imn"] == "plate.exr"
    r = run_mayaio("get", src, "imagePlaneShape1.imageName")
    assert r.returncode == 0 and r.stdout.decode().strip() == "plate.exr"
    # Not set in the file: the schema's default on both faces.
    assert s["box"]["visibility"] is True
    r = run_mayaio("get", src, "box.visibility")
    assert r.stdout.decode().strip() == "true"


def test_requires_writes_like_maya_and_keeps_the_header_line(tmp_path: Path) -> None:
    src = tmp_path / "f.ma"
    src.write_text(FIXTURE)
    s = mscene.read(src)
    s.add_requires("maya", "2024")
    out = s.to_bytes().decode()
    assert out.startswith("//Maya ASCII 2024 scene\n")
    assert '\nrequires maya "2024";\n' in out and '"maya"' not in out
    doc = s.document
    assert doc.header["version"] == "2024"
    with pytest.raises(TypeError):
        doc.header["version"] = "2025"  # type: ignore[index]


def test_code_page_names_are_found_by_get_and_set(tmp_path: Path) -> None:
    src = tmp_path / "jpbox.ma"
    src.write_bytes(
        b"//Maya ASCII 2016 scene\n//Codeset: 932\n"
        b'createNode transform -n "\x94\xa0";\n\tsetAttr ".tx" 2;\n'
    )
    r = run_mayaio("get", src, "\u7bb1.tx")
    assert r.returncode == 0, r.stderr.decode()
    assert r.stdout.decode().strip() == "2"
    out = tmp_path / "o.ma"
    by_cli = cli_bytes(src, out, "\u7bb1.tx", ["5"], False)
    assert by_cli.endswith(b'\tsetAttr ".tx" 5;\n')
    s = mscene.read(src)
    s["\u7bb1"]["tx"] = 5
    assert s.to_bytes() == by_cli
