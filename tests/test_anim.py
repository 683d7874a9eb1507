"""mayaio.anim: reading, writing and building curves and .anim files."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import mayaio
import mayaio.anim

DATA = Path(__file__).resolve().parent.parent / "crates" / "mayaio" / "tests" / "anim_data"


def test_read_a_joint_chain() -> None:
    f = mayaio.anim.read(DATA / "joint_chain.anim")
    assert (f.anim_version, f.time_unit, f.linear_unit, f.angular_unit) == (
        "1.1",
        "ntsc",
        "cm",
        "deg",
    )
    assert (f.start_time, f.end_time) == (1.0, 30.0)
    assert list(f.curves) == [
        "joint1.rotateX",
        "joint1.rotateZ",
        "joint2.rotateZ",
        "translate.translateY",
    ]
    assert f.warnings == []
    placeholder = f.entries[-1]
    assert placeholder.curve is None and placeholder.node == "joint4" and placeholder.row == 3
    rz = f.curves["joint1.rotateZ"]
    assert rz.output == "angular" and not rz.weighted
    np.testing.assert_allclose(rz.times * 30, [1, 10, 15, 22, 30])
    np.testing.assert_allclose(np.degrees(rz.values), [0, -16.774359, -1.6493069, -3.064691, 0])
    # Frames in, degrees out, through the file's units.
    np.testing.assert_allclose(f.evaluate("joint1.rotateZ", [10, 15]), [-16.774359, -1.6493069])
    assert f["joint1.rotateZ"] == rz
    ty = f.entries[3]
    assert ty.output_unit == "m" and ty.curve is not None and ty.curve.weighted
    with pytest.raises(KeyError):
        f["nope"]
    assert mayaio.read(DATA / "joint_chain.anim").curves.keys() == f.curves.keys()


def test_strict_errors_carry_line_and_column() -> None:
    with pytest.raises(mayaio.FormatError) as err:
        mayaio.anim.read(DATA / "exporter.anim")
    e = err.value
    assert (e.line, e.column) == (3, 14)
    assert e.source is not None and e.source.endswith("exporter.anim")
    assert e.expected == "';' at the end of the line"
    with pytest.raises(mayaio.FormatError) as err:
        mayaio.anim.read(
            b"animVersion 1.1;\nanim a 0 0 0;\nanimData {\n keys {\n 1 x auto auto 1 1 0;\n }\n}\n"
        )
    assert (err.value.line, err.value.column) == (5, 4)
    assert isinstance(err.value, ValueError)


def test_lenient_reading_lists_warnings() -> None:
    f = mayaio.anim.read(DATA / "exporter.anim", lenient=True)
    codes = {w.code for w in f.warnings}
    assert {"missing-semicolon", "unknown-keyword", "field-count", "global-tangent"} <= codes
    assert all(w.line and w.column for w in f.warnings)
    c = f.curves["Hips.translateX"]
    assert len(c) == 5
    assert c.in_types[3] == "spline"  # "smooth" read as spline


def test_build_evaluate_and_edit_a_curve() -> None:
    c = mayaio.anim.Curve(
        keys=[
            {"time": 0.0, "value": 0.0, "in_type": "flat", "out_type": "flat"},
            {
                "time": 1.0,
                "value": 10.0,
                "type": "fixed",
                "in_tangent": (1.0, 0.0),
                "out_tangent": (1.0, 0.0),
            },
            {"time": 2.0, "value": 0.0, "type": "linear"},
        ],
        post_infinity="oscillate",
    )
    assert c.out_types == ["flat", "fixed", "linear"]
    assert c.evaluate(1.0) == 10.0
    assert c.evaluate(3.0) == pytest.approx(c.evaluate(1.0))  # mirrored
    assert c.evaluate(0.5) == pytest.approx(5.0)  # flat into flat: a symmetric ease
    np.testing.assert_allclose(c.out_tangents[2], (1.0, 0.0))  # linear at the open end
    np.testing.assert_allclose(c.in_tangents[2], (1.0, -10.0))  # the chord
    i = c.insert_key({"time": 1.5, "value": 4.0, "type": "auto"})
    assert i == 2 and len(c) == 4
    removed = c.remove_key(2)
    assert removed["time"] == 1.5 and len(c) == 3
    c.weighted = True
    c.pre_infinity = "cycleRelative"
    assert c.weighted and c.pre_infinity == "cycleRelative"
    with pytest.raises(ValueError):
        c.pre_infinity = "sometimes"
    with pytest.raises(ValueError):
        mayaio.anim.Curve(keys=[{"time": 0, "value": 0, "type": "fixed"}])
    with pytest.raises(ValueError):
        mayaio.anim.Curve(keys=[{"time": math.nan, "value": 0}])
    with pytest.raises(KeyError):
        mayaio.anim.Curve(keys=[{"value": 0}])
    assert "3 keys" in repr(c)


def test_write_read_round_trip(tmp_path: Path) -> None:
    src = mayaio.anim.read(DATA / "every_keyword.anim")
    out = tmp_path / "out.anim"
    src.write(out)
    again = mayaio.anim.read(out)
    assert list(again.curves) == list(src.curves)
    for name, a in src.curves.items():
        b = again.curves[name]
        np.testing.assert_allclose(b.times, a.times, rtol=1e-12)
        np.testing.assert_allclose(b.values, a.values, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(b.in_tangents, a.in_tangents, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(b.out_tangents, a.out_tangents, rtol=1e-12, atol=1e-12)
        assert (a.in_types, a.weighted, a.pre_infinity) == (b.in_types, b.weighted, b.pre_infinity)


def test_write_curves_in_chosen_units(tmp_path: Path) -> None:
    c = mayaio.anim.Curve.from_arrays([0.0, 0.5, 1.0], [0.0, math.pi, 0.0], output="angular")
    path = tmp_path / "spin.anim"
    mayaio.anim.write(path, {"ball.rotateY": c}, time_unit="ntsc", angular_unit="deg")
    text = path.read_text()
    assert "timeUnit ntsc;" in text and "anim rotateY rotateY ball 0 0 0;" in text
    assert "\n    15 180 auto auto 1 1 0;\n" in text
    f = mayaio.anim.read(path)
    assert f.curves["ball.rotateY"] == c
    assert (
        mayaio.anim.to_bytes([("ball.rotateY", c)], time_unit="ntsc", angular_unit="deg")
        == path.read_bytes()
    )


def test_json_round_trip() -> None:
    src = mayaio.anim.read(DATA / "joint_chain.anim")
    text = src.to_json()
    assert '"format": "mayaio-anim"' in text
    back = mayaio.anim.from_json(text)
    assert back.curves == src.curves
    assert [e.channel for e in back.entries] == [e.channel for e in src.entries]
    with pytest.raises(mayaio.FormatError):
        mayaio.anim.from_json('{"format": "nope"}')
