"""The scene bridge: `mayaio anim export|import|eval|info` and `mayaio mov export|import`
on Maya ASCII scenes, and `mayaio.anim.from_scene`."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

import mayaio.anim
from conftest import run_mayaio, shared_path

CAMERA = ("corpus", "ma", "maya-usd", "test", "lib", "usd", "translators")
CAMERA_SCENE = (*CAMERA, "UsdExportCameraTest", "UsdExportCameraAttrSplineTest.ma")
RHINO = ("corpus", "ma", "maya-usd", "test", "testSamples", "rhino_rig", "anim_001.ma")

# A hand-made scene: two transforms, one rotation curve in degrees with a fixed tangent
# whose stored y is in radians (as Maya stores .kiy/.koy), and a translate curve.
SMALL = """//Maya ASCII 2024 scene
//Name: small.ma
//Codeset: UTF-8
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode transform -n "ball";
createNode transform -n "box";
createNode animCurveTA -n "ball_rotateZ";
\tsetAttr ".tan" 18;
\tsetAttr ".wgt" no;
\tsetAttr -s 3 ".ktv[0:2]"  1 0 4 -51.4 10 0;
\tsetAttr -s 3 ".kit[0]"  1;
\tsetAttr -s 3 ".kot[0]"  1;
\tsetAttr -s 3 ".kix[0]"  0.125;
\tsetAttr -s 3 ".kiy[0]"  0;
\tsetAttr -s 3 ".kox[0]"  0.125;
\tsetAttr -s 3 ".koy[0]"  KOY;
createNode animCurveTL -n "ball_translateX";
\tsetAttr ".tan" 2;
\tsetAttr ".wgt" no;
\tsetAttr -s 2 ".ktv[0:1]"  1 0 25 12;
\tsetAttr ".pst" 1;
connectAttr "ball_rotateZ.o" "ball.rz";
connectAttr "ball_translateX.o" "ball.tx";
// End of small.ma
""".replace("KOY", repr(math.radians(-51.4)))


@pytest.fixture()
def small(tmp_path: Path) -> Path:
    p = tmp_path / "small.ma"
    p.write_text(SMALL)
    return p


def ok(r) -> str:  # type: ignore[no-untyped-def]
    assert r.returncode == 0, r.stderr.decode()
    return r.stdout.decode()


def test_eval_scene_channels_by_short_long_and_curve_name(small: Path) -> None:
    out = json.loads(
        ok(run_mayaio("anim", "eval", small, "ball.tx", "--frames", "1:25:12", "--json"))
    )
    assert out["curves"][0]["channel"] == "ball.translateX"
    assert out["curves"][0]["values"] == [0.0, 6.0, 12.0]
    info = json.loads(ok(run_mayaio("anim", "info", small, "--json")))
    tx = next(c for c in info["curves"] if c["channel"] == "ball.translateX")
    assert tx["post_infinity"] == "linear" and tx["tangent_types"] == ["linear"]
    # The curve node's own name finds the channel it drives; values at keys are .ktv.
    out = json.loads(
        ok(run_mayaio("anim", "eval", small, "ball_rotateZ", "--at", "1,4,10", "--json"))
    )
    assert out["curves"][0]["channel"] == "ball.rotateZ"
    assert out["curves"][0]["values"] == [0.0, -51.4, 0.0]


def test_fixed_tangent_y_is_radians(small: Path) -> None:
    # .koy -0.89709 rad over .kox 0.125 s: the chord to the next key (-51.4 deg in
    # 3 frames = 0.125 s). Read as radians, the curve leaves key 0 along that chord.
    [rot] = [c for c in mayaio.anim.from_scene(small) if c.name == "ball_rotateZ"]
    out = rot.curve.out_tangents[0]
    assert out[1] / out[0] == pytest.approx(math.radians(-51.4) / 0.125, rel=1e-9)
    assert rot.driven[0].channel == "ball.rotateZ"
    assert rot.driven[0].attribute == "rotate.rotateZ"
    assert rot.units["angular"] == "deg"


def test_export_writes_a_proper_anim_file(small: Path, tmp_path: Path) -> None:
    target = tmp_path / "out.anim"
    ok(run_mayaio("anim", "export", small, "-o", target))
    text = target.read_text()
    assert "anim rotate.rotateZ rotateZ ball 0 0 0;" in text
    assert "anim translate.translateX translateX ball 0 0 1;" in text
    f = mayaio.anim.read(target)
    assert sorted(f.curves) == ["ball.rotateZ", "ball.translateX"]
    assert f.angular_unit == "deg" and f.time_unit == "film"
    # Hierarchy export: placeholders for nodes without curves.
    ok(run_mayaio("anim", "export", small, "-o", target, "--nodes", "box,ball"))
    lines = [ln for ln in target.read_text().splitlines() if ln.startswith("anim ")]
    assert lines[0] == "anim box 0 0 0;"
    assert lines[1].startswith("anim rotate.rotateZ rotateZ ball 1 0 0")


def test_import_creates_curves_and_round_trips(small: Path, tmp_path: Path) -> None:
    anim = tmp_path / "ball.anim"
    ok(run_mayaio("anim", "export", small, "-o", anim))
    # Onto the other node by order, shifted by 10 frames.
    out = tmp_path / "box.ma"
    report = json.loads(
        ok(
            run_mayaio(
                "anim",
                "import",
                small,
                anim,
                "-o",
                out,
                "--nodes",
                "box",
                "--by-order",
                "--time-offset",
                "10",
                "--json",
            )
        )
    )
    assert [c["plug"] for c in report["created"]] == ["box.rotateZ", "box.translateX"]
    text = out.read_text()
    assert 'connectAttr "box_rotateZ.o" "box.rz";' in text
    assert text.startswith(SMALL.split("// End")[0][:200])  # untouched bytes stay
    ev = json.loads(
        ok(run_mayaio("anim", "eval", out, "box.rz", "ball.rz", "--at", "4,14", "--json"))
    )
    box, ball = (c["values"] for c in ev["curves"])
    assert box[1] == pytest.approx(ball[0], abs=1e-12) and box[1] == pytest.approx(-51.4)
    # export -> import (replace) -> export is stable.
    again = tmp_path / "again.ma"
    ok(run_mayaio("anim", "import", small, anim, "-o", again))
    second = tmp_path / "second.anim"
    ok(run_mayaio("anim", "export", again, "-o", second))
    assert second.read_text() == anim.read_text()


def test_merge_and_insert(small: Path, tmp_path: Path) -> None:
    patch = tmp_path / "patch.anim"
    patch.write_text(
        "animVersion 1.1;\nmayaVersion 2024;\ntimeUnit film;\nlinearUnit cm;\nangularUnit deg;\n"
        "anim translate.translateX translateX ball 0 0 0;\nanimData {\n  input time;\n"
        "  output linear;\n  weighted 0;\n  preInfinity constant;\n  postInfinity constant;\n"
        "  keys {\n    25 100 linear linear 1 1 0;\n    30 50 linear linear 1 1 0;\n  }\n}\n"
    )
    merged = tmp_path / "merged.ma"
    ok(run_mayaio("anim", "import", small, patch, "-o", merged, "--mode", "merge"))
    ev = json.loads(ok(run_mayaio("anim", "eval", merged, "ball.tx", "--at", "1,25,30", "--json")))
    assert ev["curves"][0]["values"] == [0.0, 100.0, 50.0]
    inserted = tmp_path / "inserted.ma"
    ok(run_mayaio("anim", "import", small, patch, "-o", inserted, "--mode", "insert"))
    ev = json.loads(
        ok(run_mayaio("anim", "eval", inserted, "ball.tx", "--at", "1,25,30,30", "--json"))
    )
    # The existing key at 25 moved by the clipboard's length (5 frames) to 30, then the
    # pasted key at 30 replaced it: keys 1, 25 (pasted), 30 (pasted).
    assert ev["curves"][0]["values"][:3] == [0.0, 100.0, 50.0]
    # The untouched curve keeps its node and bytes.
    assert 'createNode animCurveTA -n "ball_rotateZ";' in merged.read_text()


def test_errors_are_clear(small: Path, tmp_path: Path) -> None:
    r = run_mayaio("anim", "eval", small, "box.tx", "--at", "1")
    assert r.returncode == 2 and b"no curve" in r.stderr
    anim = tmp_path / "ball.anim"
    ok(run_mayaio("anim", "export", small, "-o", anim))
    text = anim.read_text().replace(" ball ", " nosuch ")
    anim.write_text(text)
    r = run_mayaio("anim", "import", small, anim, "-o", tmp_path / "x.ma")
    assert r.returncode != 0 and b"nosuch" in r.stderr
    assert not (tmp_path / "x.ma").exists()
    # Every curve skipped: nothing pasted is a failure, and nothing is written.
    r = run_mayaio("anim", "import", small, anim, "-o", tmp_path / "x.ma", "--skip-missing")
    assert r.returncode == 1 and b"nothing pasted" in r.stderr
    assert not (tmp_path / "x.ma").exists()


def test_mov_export_and_import_with_scenes(small: Path, tmp_path: Path) -> None:
    mov = tmp_path / "ball.mov"
    ok(run_mayaio("mov", "export", small, "ball.tx", "ball.rz", "-o", mov, "--frames", "1:25"))
    rows = np.loadtxt(mov)
    assert rows.shape == (25, 2)
    assert (
        rows[0].tolist() == [0.0, 0.0]
        and rows[24, 0] == 12.0
        and rows[3, 1] == pytest.approx(-51.4)
    )
    out = tmp_path / "keyed.ma"
    ok(
        run_mayaio(
            "mov",
            "import",
            mov,
            "-o",
            out,
            "--scene",
            small,
            "--channels",
            "box.tx,box.rz",
            "--start",
            "1",
        )
    )
    ev = json.loads(
        ok(run_mayaio("anim", "eval", out, "box.tx", "box.rz", "--at", "4,13", "--json"))
    )
    assert ev["curves"][0]["values"] == pytest.approx(rows[[3, 12], 0].tolist(), abs=1e-9)
    assert ev["curves"][1]["values"] == pytest.approx(rows[[3, 12], 1].tolist(), abs=1e-9)


def test_corpus_camera_scene() -> None:
    scene = shared_path(*CAMERA_SCENE)
    info = json.loads(ok(run_mayaio("anim", "info", scene, "--json")))
    assert len(info["curves"]) == 8
    # The transform and its shape share the name: the animated one is picked.
    ev = json.loads(
        ok(run_mayaio("anim", "eval", scene, "orthoCamera.fl", "--at", "0,3,5", "--json"))
    )
    assert ev["curves"][0]["values"] == [35.0, 89.22747826086956, 2.5]


def test_from_scene_matches_ktv_on_the_corpus() -> None:
    scene = shared_path(*RHINO)
    text = scene.read_text(errors="replace")
    expected = len(re.findall(r"^createNode animCurveT[LAUT] ", text, flags=re.M))
    curves = mayaio.anim.from_scene(scene)
    assert len(curves) == expected > 100
    # Curves on referenced nodes are followed through the placeholder edits.
    driven = {d.channel for c in curves for d in c.driven}
    assert "rhino_rig_030:rt_ft_scapular_002_cnt.translateY" in driven
    [c] = [c for c in curves if c.name == "rt_ft_scapular_002_cnt_translateY"]
    frames = np.array([2, 11, 28, 36, 48, 72], dtype=float)
    assert np.allclose(c.curve.times * 24.0, frames, rtol=0, atol=1e-12)
    values = c.curve.evaluate(c.curve.times)
    assert values[1] == -12.482668032265932 and values[2] == -20.758761145906021
    # And the CLI round trip on a referencing scene.
    ok(run_mayaio("anim", "eval", scene, "rhino_rig_030:rt_ft_scapular_002_cnt.ty", "--at", "11"))
