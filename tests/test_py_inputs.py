"""Every public reader takes the same inputs: a str or os.PathLike name (a name that is not
UTF-8 as surrogate-escaped str), the file's content (bytes, bytearray, memoryview) and a
binary file object (io.BytesIO, open(..., "rb")); `pipe:` names once enabled."""

from __future__ import annotations

import io
import json
import os
import shutil
import sys
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pytest

import mayaio
import mayaio.anim
import mayaio.ascii
import mayaio.iff
import mayaio.image
import mayaio.mov
import mayaio.scene

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"
ANIM_DATA = ROOT / "crates" / "mayaio" / "tests" / "anim_data"

CURVE_SCENE = (
    b"//Maya ASCII 2024 scene\n"
    b'requires maya "2024";\n'
    b"currentUnit -l centimeter -a degree -t film;\n"
    b'createNode transform -n "ball";\n'
    b'createNode animCurveTL -n "ball_translateY";\n'
    b'\tsetAttr -s 2 ".ktv[0:1]"  1 0 24 10;\n'
    b'connectAttr "ball_translateY.o" "ball.ty";\n'
)
MOV = b"1 2 3\n4 5 6\n"

Reader = Callable[[Any], Any]


def _anim_json() -> bytes:
    return mayaio.anim.read(EXAMPLES / "bouncing_ball.anim").to_json().encode()


def _pixels(image: mayaio.image.Image) -> tuple[tuple[int, ...], int]:
    assert image.pixels is not None
    return image.pixels.shape, int(image.pixels.sum())


# name -> (file name, content, reader returning something comparable)
READERS: dict[str, tuple[str, Callable[[], bytes], Reader]] = {
    "scene.read": (
        "scene.ma",
        lambda: (EXAMPLES / "scene.ma").read_bytes(),
        lambda s: sorted(n.name for n in mayaio.scene.read(s).nodes()),
    ),
    "ascii.read": (
        "scene.ma",
        lambda: (EXAMPLES / "scene.ma").read_bytes(),
        lambda s: mayaio.ascii.read(s).to_bytes(),
    ),
    "ascii.iter_statements": (
        "scene.ma",
        lambda: (EXAMPLES / "scene.ma").read_bytes(),
        lambda s: [st.text for st in mayaio.ascii.iter_statements(s)],
    ),
    "ascii.check": (
        "bad.ma",
        lambda: b'//Maya ASCII 2024 scene\ncreateNode script -n "s";\npython("x");\n',
        lambda s: [d.code for d in mayaio.ascii.check(s)],
    ),
    "anim.read": (
        "ball.anim",
        lambda: (EXAMPLES / "bouncing_ball.anim").read_bytes(),
        lambda s: sorted(mayaio.anim.read(s).curves),
    ),
    "anim.read_atom": (
        "jump.atom",
        lambda: (ANIM_DATA / "jump.atom").read_bytes(),
        lambda s: [c for c, _ in mayaio.anim.read_atom(s).curves],
    ),
    "anim.from_scene": (
        "curves.ma",
        lambda: CURVE_SCENE,
        lambda s: [(c.name, [p.channel for p in c.driven]) for c in mayaio.anim.from_scene(s)],
    ),
    "anim.from_json": (
        "ball.json",
        _anim_json,
        lambda s: sorted(mayaio.anim.from_json(s).curves),
    ),
    "mov.read": ("take.mov", lambda: MOV, lambda s: mayaio.mov.read(s).tolist()),
    "iff.read": (
        "particles.iff",
        lambda: (EXAMPLES / "particles.iff").read_bytes(),
        lambda s: [(b.path, b.size) for b in mayaio.iff.read(s).blocks()],
    ),
    "iff.check": (
        "broken.iff",
        lambda: b"FORM\x00\x00\x00\x40TEST" + b"ABCD\x00\x00\x00\x02xy",
        lambda s: [(d.code, d.offset) for d in mayaio.iff.check(s)],
    ),
    "image.read": (
        "render.iff",
        lambda: (EXAMPLES / "render.iff").read_bytes(),
        lambda s: _pixels(mayaio.image.read(s)),
    ),
    "image.info": (
        "render.iff",
        lambda: (EXAMPLES / "render.iff").read_bytes(),
        lambda s: (lambda i: (i["width"], i["height"]))(mayaio.image.info(s)),
    ),
    "mayaio.read": (
        "ball.anim",
        lambda: (EXAMPLES / "bouncing_ball.anim").read_bytes(),
        lambda s: sorted(mayaio.read(s).curves),
    ),
    "audit": (
        "scene.ma",
        lambda: (EXAMPLES / "scene.ma").read_bytes(),
        lambda s: mayaio.audit(s, follow_references=False)["verdict"],
    ),
    "deps": (
        "scene.ma",
        lambda: (EXAMPLES / "scene.ma").read_bytes(),
        lambda s: sorted(d.written for d in mayaio.deps(s).dependencies),
    ),
}

# Every reader takes every form now (the job functions too: tests/test_py_job_inputs.py).
NAME_OR_BYTES_ONLY: set[str] = set()


def _forms(path: Path, data: bytes) -> dict[str, Callable[[], Any]]:
    return {
        "str": lambda: str(path),
        "PathLike": lambda: path,
        "bytes": lambda: data,
        "bytearray": lambda: bytearray(data),
        "memoryview": lambda: memoryview(data),
        "BytesIO": lambda: io.BytesIO(data),
        "open-rb": lambda: open(path, "rb"),
    }


@pytest.mark.parametrize("reader", sorted(READERS))
def test_every_reader_takes_every_form(reader: str, tmp_path: Path) -> None:
    name, content, read = READERS[reader]
    data = content()
    path = tmp_path / name
    path.write_bytes(data)
    expected = read(str(path))
    assert expected, f"{reader}: an empty result compares nothing"
    for form, make in _forms(path, data).items():
        if reader in NAME_OR_BYTES_ONLY and form in ("BytesIO", "open-rb"):
            continue
        obj = make()
        try:
            got = read(obj)
        finally:
            if hasattr(obj, "close"):
                obj.close()
        assert got == expected, (reader, form)


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX file names are bytes")
@pytest.mark.parametrize("reader", sorted(set(READERS) - NAME_OR_BYTES_ONLY))
def test_names_that_are_not_utf8(reader: str, tmp_path: Path) -> None:
    name, content, read = READERS[reader]
    data = content()
    plain = tmp_path / name
    plain.write_bytes(data)
    odd = os.fsdecode(b"x\xff" + os.fsencode(name))  # 'x\udcff...': surrogate-escaped
    assert "\udcff" in odd
    try:
        (tmp_path / odd).write_bytes(data)
    except (OSError, UnicodeEncodeError):
        pytest.skip("the file system refuses a name with byte 0xFF")
    expected = read(str(plain))
    assert read(str(tmp_path / odd)) == expected, reader
    assert read(tmp_path / odd) == expected, reader


def test_a_non_utf8_name_is_named_in_messages(tmp_path: Path) -> None:
    odd = tmp_path / os.fsdecode(b"bad\xff.anim")
    odd.write_bytes(b"animVersion 1.1;\nanim a 0 0 0;\nanimData {\n keys {\n 1 x;\n }\n}\n")
    with pytest.raises(mayaio.FormatError) as e:
        mayaio.anim.read(odd)
    assert e.value.source is not None and "bad" in e.value.source
    f = mayaio.anim.read(odd, lenient=True)
    assert f.warnings and all(w.file and "bad" in w.file for w in f.warnings)


def test_missing_files_and_wrong_types(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError):
        mayaio.anim.read(tmp_path / "nope.anim")
    with pytest.raises(FileNotFoundError):
        mayaio.scene.read(tmp_path / "nope.ma")
    for reader in (mayaio.anim.read, mayaio.iff.read, mayaio.ascii.read, mayaio.image.open):
        with pytest.raises(TypeError, match=r"path .*content .*file object"):
            reader(12)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="binary mode"):
        mayaio.anim.read(io.StringIO("animVersion 1.1;\n"))  # type: ignore[arg-type]


def test_writers_take_pathlike_targets(tmp_path: Path) -> None:
    f = mayaio.anim.read(EXAMPLES / "bouncing_ball.anim")
    f.write(tmp_path / "a.anim")
    assert (tmp_path / "a.anim").read_bytes() == f.to_bytes()
    mayaio.mov.write(tmp_path / "m.mov", np.array([[1.0, 2.0]]))
    assert mayaio.mov.read(tmp_path / "m.mov").tolist() == [[1.0, 2.0]]
    doc = mayaio.ascii.read(EXAMPLES / "scene.ma")
    doc.write(tmp_path / "s.ma")
    assert (tmp_path / "s.ma").read_bytes() == (EXAMPLES / "scene.ma").read_bytes()
    scene = mayaio.scene.read(EXAMPLES / "scene.ma")
    scene.write(tmp_path / "t.ma")
    assert (tmp_path / "t.ma").read_bytes() == (EXAMPLES / "scene.ma").read_bytes()
    # The library's writers take logical names: a target that is not UTF-8 is refused
    # with a message, never written under a mangled name.
    if sys.platform != "win32":
        with pytest.raises(ValueError, match="not valid UTF-8"):
            f.write(tmp_path / os.fsdecode(b"out\xff.anim"))
        assert [p.name for p in tmp_path.iterdir() if "out" in p.name] == []


@pytest.mark.skipif(shutil.which("cat") is None, reason="needs cat")
def test_pipe_names_are_enabled_as_on_the_command_line(tmp_path: Path) -> None:
    anim = EXAMPLES / "bouncing_ball.anim"
    name = f"pipe:cat {anim}"
    assert mayaio.io_options() == {"allow_exec": False, "allow_remote": False}
    with pytest.raises(PermissionError, match="allow-exec"):
        mayaio.anim.read(name)
    mayaio.set_io_options(allow_exec=True)
    try:
        assert mayaio.io_options()["allow_exec"] is True
        assert sorted(mayaio.anim.read(name).curves) == sorted(mayaio.anim.read(anim).curves)
        assert (
            mayaio.ascii.read(f"pipe:cat {EXAMPLES / 'scene.ma'}").to_bytes()
            == (EXAMPLES / "scene.ma").read_bytes()
        )
    finally:
        mayaio.set_io_options(allow_exec=False)
    with pytest.raises(PermissionError):
        mayaio.anim.read(name)
    with pytest.raises(PermissionError, match="allow-remote"):
        mayaio.anim.read("somehost:walk.anim")


def test_json_text_is_still_json_for_from_json() -> None:
    text = _anim_json().decode()
    assert json.loads(text)
    assert sorted(mayaio.anim.from_json(text).curves) == sorted(
        mayaio.anim.read(EXAMPLES / "bouncing_ball.anim").curves
    )
