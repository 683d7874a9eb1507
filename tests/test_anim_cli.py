"""`mayaio anim info|eval|plot|convert`."""

from __future__ import annotations

import json
import os
import struct
import subprocess
from pathlib import Path

import numpy as np
import pytest

import mayaio.anim
from conftest import mayaio_exe, run_mayaio

DATA = Path(__file__).resolve().parent.parent / "crates" / "mayaio" / "tests" / "anim_data"


def test_info_text_and_json() -> None:
    r = run_mayaio("anim", "info", DATA / "joint_chain.anim")
    assert r.returncode == 0, r.stderr
    text = r.stdout.decode()
    assert (
        "4 curves, 1 placeholders" in text
        and "joint2.rotateZ" in text
        and "approximate tangents" in text
    )
    r = run_mayaio("anim", "info", DATA / "joint_chain.anim", "--json")
    info = json.loads(r.stdout)
    assert [c["channel"] for c in info["curves"]][:2] == ["joint1.rotateX", "joint1.rotateZ"]
    assert info["curves"][1]["time_range"] == [1.0, 30.0]
    assert info["placeholders"][0]["node"] == "joint4"


def test_eval_matches_the_library() -> None:
    r = run_mayaio(
        "anim",
        "eval",
        DATA / "joint_chain.anim",
        "joint1.rotateZ",
        "joint2.rotateZ",
        "--frames",
        "-5:40:0.5",
        "--json",
    )
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    f = mayaio.anim.read(DATA / "joint_chain.anim")
    for c in out["curves"]:
        np.testing.assert_array_equal(c["values"], f.evaluate(c["channel"], np.array(out["times"])))
    r = run_mayaio("anim", "eval", DATA / "joint_chain.anim", "--at", "10,15")
    lines = r.stdout.decode().splitlines()
    assert lines[0].startswith("# time\tjoint1.rotateX") and lines[1].split("\t")[2] == "-16.774359"
    r = run_mayaio("anim", "eval", DATA / "joint_chain.anim", "nope", "--at", "1")
    assert r.returncode == 2 and b"no curve" in r.stderr
    r = run_mayaio("anim", "eval", DATA / "exporter.anim", "--at", "1")
    assert r.returncode == 1 and b"exporter.anim:3:14" in r.stderr
    r = run_mayaio("anim", "eval", DATA / "exporter.anim", "--at", "1", "--lenient")
    assert r.returncode == 0 and b"warning" in r.stderr


def png_size(path: Path) -> tuple[int, int]:
    head = path.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", head[16:24])


def run_with_env(
    env: dict[str, str], *args: str | os.PathLike[str]
) -> subprocess.CompletedProcess[bytes]:
    return subprocess.run(
        [*mayaio_exe(), *map(str, args)], capture_output=True, timeout=600, env=env
    )


@pytest.mark.parametrize("font", [None, "none"])
def test_plot_writes_a_png(tmp_path: Path, font: str | None) -> None:
    out = tmp_path / "plot.png"
    env = dict(os.environ)
    if font:
        env["MAYAIO_PLOT_FONT"] = font
    r = run_with_env(
        env,
        "anim",
        "plot",
        DATA / "joint_chain.anim",
        "-o",
        out,
        "--width",
        "800",
        "--panel-height",
        "200",
    )
    assert r.returncode == 0, r.stderr
    assert png_size(out) == (800, 800)
    r = run_with_env(
        env,
        "anim",
        "plot",
        DATA / "joint_chain.anim",
        "joint2.rotateZ",
        "-o",
        out,
        "--frames",
        "-30:60",
    )
    assert r.returncode == 0, r.stderr
    assert png_size(out) == (1200, 280)


def test_convert_anim_json_anim(tmp_path: Path) -> None:
    j = tmp_path / "chain.json"
    a = tmp_path / "chain.anim"
    assert run_mayaio("anim", "convert", DATA / "joint_chain.anim", j).returncode == 0
    doc = json.loads(j.read_text())
    assert doc["format"] == "mayaio-anim" and doc["entries"][4]["curve"] is None
    assert run_mayaio("anim", "convert", j, a).returncode == 0
    assert mayaio.anim.read(a).curves == mayaio.anim.read(DATA / "joint_chain.anim").curves
    r = run_mayaio("anim", "convert", DATA / "every_keyword.anim", "-", "--anim-version", "1.0")
    assert r.returncode == 2 and b"weighted" in r.stderr
    r = run_mayaio("anim", "convert", DATA / "joint_chain.anim", "-", "--to", "json")
    assert r.returncode == 0 and json.loads(r.stdout)["header"]["time_unit"] == "ntsc"
