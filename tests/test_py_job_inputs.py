"""The job functions (audit, clean, deps, repath, diff, textconv, requires, downgrade) take
their inputs as every reader does (one conversion, crates/mayaio-python/src/source.rs): a
path, a name that is not UTF-8 (surrogate-escaped str, or an os.PathLike giving bytes),
and a binary file object, with the same result from each; and they write the same bytes
to a path, a name that is not UTF-8 and a binary file object. `mayaio.read` reads a
stream once."""

from __future__ import annotations

import dataclasses
import io
import os
import shutil
import sys
import threading
from pathlib import Path
from typing import Any, Callable

import pytest

import mayaio

posix_only = pytest.mark.skipif(sys.platform == "win32", reason="POSIX file names are bytes")

SCENE = """//Maya ASCII 2024 scene
//Name: a.ma
//Codeset: UTF-8
requires maya "2024";
requires "stereoCamera" "10.0";
currentUnit -l centimeter -a degree -t film;
fileInfo "product" "Maya 2024";
createNode transform -n "pCube1";
\trename -uid "11111111-0000-0000-0000-000000000001";
\tsetAttr ".tx" 5;
createNode file -n "wood";
\tsetAttr ".ftn" -type "string" "/proj/sourceimages/wood.png";
createNode script -n "vaccine_gene";
\tsetAttr ".b" -type "string" "petri_dish_path = 1\\npetri_dish_gene = 2";
\tsetAttr ".st" 1;
\tsetAttr ".stp" 1;
// End of a.ma
"""
DATA = SCENE.encode()
OTHER = SCENE.replace('".tx" 5', '".tx" 7').encode()


class BytesPath:
    """An os.PathLike whose path is bytes (what os.fsencode gives)."""

    def __init__(self, path: bytes) -> None:
        self.path = path

    def __fspath__(self) -> bytes:
        return self.path


def _odd_name(stem: str) -> bytes:
    return b"x\xff" + stem.encode()


def _write_odd(tmp_path: Path, stem: str, data: bytes) -> bytes:
    """Writes `data` under a name with byte 0xFF; returns the name's bytes (skips the test
    when the file system refuses such a name)."""
    raw = os.fsencode(tmp_path) + b"/" + _odd_name(stem)
    try:
        with open(raw, "wb") as f:
            f.write(data)
    except OSError:
        pytest.skip("the file system refuses a name with byte 0xFF")
    return raw


def _inputs(tmp_path: Path, data: bytes) -> dict[str, Callable[[], Any]]:
    """Every form of one input, all with the same content."""
    plain = tmp_path / "a.ma"
    plain.write_bytes(data)
    forms: dict[str, Callable[[], Any]] = {
        "str": lambda: str(plain),
        "PathLike": lambda: plain,
        "BytesIO": lambda: io.BytesIO(data),
        "open-rb": lambda: open(plain, "rb"),  # noqa: SIM115 (closed by the caller)
    }
    if sys.platform != "win32":
        raw = _write_odd(tmp_path, "a.ma", data)
        forms["non-utf8 str"] = lambda: os.fsdecode(raw)
        forms["non-utf8 bytes PathLike"] = lambda: BytesPath(raw)
    return forms


# Fields that name the input (a file object has no name, a name that is not UTF-8 is shown
# with U+FFFD): everything else must be equal.
NAMES = {"file", "a", "b", "written"}


def _unnamed(v: Any) -> Any:
    if dataclasses.is_dataclass(v) and not isinstance(v, type):
        v = dataclasses.asdict(v)
    if isinstance(v, dict):
        return {k: _unnamed(x) for k, x in v.items() if k not in NAMES}
    return v


JOBS: dict[str, Callable[[Any, Path], Any]] = {
    "audit": lambda s, _: mayaio.audit(s, follow_references=False),
    "clean": lambda s, _: mayaio.clean(s),
    # Content has no folder: `tried` lists the scene's own folder only for a file.
    "deps": lambda s, _: [
        {k: v for k, v in dataclasses.asdict(d).items() if k != "tried"}
        for d in mayaio.deps(s).dependencies
    ],
    "repath": lambda s, _: (
        lambda r: ([dataclasses.asdict(c) for c in r.changes], r.data, r.sha256_after)
    )(mayaio.repath(s, ["/proj=/studio/proj"])),
    "diff a": lambda s, other: mayaio.diff(s, other),
    "diff b": lambda s, other: mayaio.diff(other, s),
    "textconv": lambda s, _: mayaio.textconv(s),
    "requires": lambda s, _: mayaio.requires(s, remove=["stereoCamera"]),
    "downgrade": lambda s, _: mayaio.downgrade(s, "2015"),
}


@pytest.mark.parametrize("job", sorted(JOBS))
def test_every_job_takes_every_input_form(job: str, tmp_path: Path) -> None:
    other = tmp_path / "other.ma"
    other.write_bytes(OTHER)
    run = JOBS[job]
    forms = _inputs(tmp_path, DATA)
    expected = _unnamed(run(forms["str"](), other))
    assert expected, f"{job}: an empty result compares nothing"
    for form, make in forms.items():
        obj = make()
        try:
            got = _unnamed(run(obj, other))
        finally:
            if hasattr(obj, "close"):
                obj.close()
        assert got == expected, (job, form)


def test_reports_name_the_input(tmp_path: Path) -> None:
    forms = _inputs(tmp_path, DATA)
    assert mayaio.audit(forms["str"]())["file"] == str(tmp_path / "a.ma")
    assert mayaio.requires(forms["open-rb"]())["file"] == str(tmp_path / "a.ma")
    if "non-utf8 str" in forms:
        shown = mayaio.downgrade(forms["non-utf8 str"](), "2015")["file"]
        assert shown.endswith("x\ufffda.ma"), shown  # named, never silently another file
    r = mayaio.diff(io.BytesIO(DATA), io.BytesIO(OTHER))
    assert r["a"] != r["b"] and r["attributes"]


# job -> writes `source` to `output` and returns nothing
WRITERS: dict[str, Callable[[Any, Any], Any]] = {
    "requires": lambda s, o: mayaio.requires(s, remove=["stereoCamera"], output=o),
    "downgrade": lambda s, o: mayaio.downgrade(s, "2015", output=o),
    "clean": lambda s, o: mayaio.clean(s, output=o),
    "repath": lambda s, o: mayaio.repath(s, ["/proj=/studio/proj"], output=o),
}


@pytest.mark.parametrize("job", sorted(WRITERS))
def test_every_job_writes_the_same_bytes_to_every_output(job: str, tmp_path: Path) -> None:
    write = WRITERS[job]
    forms = _inputs(tmp_path, DATA)
    first = tmp_path / "first.ma"
    write(forms["str"](), str(first))
    expected = first.read_bytes()
    assert expected != DATA, f"{job}: the edit changed nothing"
    for form, make in forms.items():
        src = make()
        out = tmp_path / f"out-{len(os.listdir(tmp_path))}.ma"
        write(src, out)
        assert out.read_bytes() == expected, (job, form, "path")
        buf = io.BytesIO()
        write(make(), buf)
        assert buf.getvalue() == expected, (job, form, "BytesIO")
        with open(tmp_path / "via-file.ma", "wb") as f:
            write(make(), f)
        assert (tmp_path / "via-file.ma").read_bytes() == expected, (job, form, "open-wb")
        for s in (src,):
            if hasattr(s, "close"):
                s.close()


@posix_only
@pytest.mark.parametrize("job", sorted(WRITERS))
def test_outputs_named_by_bytes_that_are_not_utf8(job: str, tmp_path: Path) -> None:
    write = WRITERS[job]
    src = tmp_path / "a.ma"
    src.write_bytes(DATA)
    write(src, tmp_path / "first.ma")
    expected = (tmp_path / "first.ma").read_bytes()
    folder = os.fsencode(tmp_path)
    raw = folder + b"/" + _odd_name("out.ma")
    try:
        write(src, os.fsdecode(raw))
    except OSError:
        pytest.skip("the file system refuses a name with byte 0xFF")
    assert _odd_name("out.ma") in os.listdir(folder)  # the very bytes, not a U+FFFD name
    with open(raw, "rb") as f:
        assert f.read() == expected
    os.remove(raw)
    write(src, raw)  # bytes as a path
    write(src, BytesPath(raw + b"2"))
    for name in (raw, raw + b"2"):
        with open(name, "rb") as f:
            assert f.read() == expected, name
    assert not [n for n in os.listdir(folder) if b"\xef\xbf\xbd" in n]  # nothing mangled


@posix_only
def test_in_place_on_a_name_that_is_not_utf8(tmp_path: Path) -> None:
    src = tmp_path / "a.ma"
    src.write_bytes(DATA)
    mayaio.repath(src, ["/proj=/studio/proj"], output=tmp_path / "expected.ma")
    raw = _write_odd(tmp_path, "a.ma", DATA)
    r = mayaio.repath(os.fsdecode(raw), ["/proj=/studio/proj"], in_place=True)
    assert r.data is None and r.changes
    with open(raw, "rb") as f:
        assert f.read() == (tmp_path / "expected.ma").read_bytes()
    mayaio.requires(BytesPath(raw), remove=["stereoCamera"], in_place=True)
    with open(raw, "rb") as f:
        assert b'requires "stereoCamera"' not in f.read()
    # clean's in-place backup is named after the file: refused with a message, not mangled.
    with pytest.raises(ValueError, match="output="):
        mayaio.clean(os.fsdecode(raw), in_place=True)
    # The output naming the input is refused for these names too.
    with pytest.raises(ValueError, match="input file"):
        mayaio.downgrade(os.fsdecode(raw), "2015", output=BytesPath(raw))


def test_write_convention_with_content(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="content"):
        mayaio.requires(io.BytesIO(DATA), remove=["stereoCamera"], in_place=True)
    with pytest.raises(ValueError, match="content"):
        mayaio.repath(DATA, ["/proj=/x"], in_place=True)
    with pytest.raises(ValueError, match="not both"):
        mayaio.downgrade(io.BytesIO(DATA), "2015", output=tmp_path / "o.ma", in_place=True)
    with pytest.raises(TypeError, match="output must be"):
        mayaio.downgrade(io.BytesIO(DATA), "2015", output=12)  # type: ignore[arg-type]
    src = tmp_path / "a.ma"
    src.write_bytes(DATA)
    with pytest.raises(ValueError, match="input file"):
        mayaio.requires(src, remove=["stereoCamera"], output=str(src))
    assert src.read_bytes() == DATA


SMALL = b'//Maya ASCII 2024 scene\nrequires maya "2024";\ncreateNode transform -n "p";\n'


def _piped(data: bytes) -> tuple[int, threading.Thread]:
    """The read end of a pipe that a thread fills with `data` (then closes)."""
    r, w = os.pipe()

    def feed() -> None:
        with os.fdopen(w, "wb") as f:
            f.write(data)

    t = threading.Thread(target=feed)
    t.start()
    return r, t


@posix_only
def test_read_takes_a_pipe_once() -> None:
    """`fd:N` of a pipe: the sniffing read and the reader's read are one read (a second
    read of the pipe would get nothing)."""
    r, t = _piped(SMALL)
    try:
        scene = mayaio.read(f"fd:{r}")
    finally:
        t.join()
        os.close(r)
    assert [n.name for n in scene.nodes() if n.name == "p"] == ["p"]


@posix_only
def test_read_takes_a_non_seekable_file_object_once() -> None:
    r, t = _piped(SMALL)
    with os.fdopen(r, "rb") as f:
        scene = mayaio.read(f)
        t.join()
        assert f.read() == b""  # consumed, once
    assert "p" in [n.name for n in scene.nodes()]


@pytest.mark.skipif(shutil.which("sh") is None, reason="needs sh")
def test_read_runs_a_pipe_command_once(tmp_path: Path) -> None:
    scene_file = tmp_path / "s.ma"
    scene_file.write_bytes(SMALL)
    runs = tmp_path / "runs"
    mayaio.set_io_options(allow_exec=True)
    try:
        scene = mayaio.read(f"pipe:echo run >> '{runs}'; cat '{scene_file}'")
    finally:
        mayaio.set_io_options(allow_exec=False)
    assert "p" in [n.name for n in scene.nodes()]
    assert runs.read_text().splitlines() == ["run"]  # the command ran once
