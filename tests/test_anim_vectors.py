"""The evaluator, driven from Python, against AnimX's samples and Maya 2023's."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import mayaio.anim
from conftest import shared_path

LINEAR = "linear"


def build(case: dict) -> mayaio.anim.Curve:
    original = case["keys"]
    keys = [dict(k) for k in original]
    # The vectors' generator draws a straight line from a key whose *previous* span is
    # linear/linear even when its own out-tangent is not (Maya shapes a span by the two
    # tangents facing it). Make those spans linear/linear so both sides draw the line.
    for i in range(1, len(keys) - 1):
        before = original[i - 1]["out_type"] == LINEAR and original[i]["in_type"] == LINEAR
        after = original[i]["out_type"] == LINEAR and original[i + 1]["in_type"] == LINEAR
        if before and not after:
            keys[i]["out_type"] = LINEAR
            keys[i + 1]["in_type"] = LINEAR
    return mayaio.anim.Curve(
        keys=keys,
        weighted=case["weighted"],
        pre_infinity=case["pre_infinity"],
        post_infinity=case["post_infinity"],
    )


def cases() -> list[dict]:
    path = shared_path("vectors", "anim", "animx-eval.jsonl")
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def test_every_animx_sample_agrees() -> None:
    checked = 0
    for case in cases():
        raw = mayaio.anim.Curve(
            keys=case["keys"],
            weighted=case["weighted"],
            pre_infinity=case["pre_infinity"],
            post_infinity=case["post_infinity"],
        )
        # Computed tangents (auto, automix, autoease, linear, flat, step) equal AnimX's.
        ours_in, ours_out = raw.in_tangents, raw.out_tangents
        theirs_in = np.array([k["in_tangent"] for k in case["keys"]])
        theirs_out = np.array([k["out_tangent"] for k in case["keys"]])
        np.testing.assert_allclose(ours_in, theirs_in, rtol=1e-12, atol=1e-12, err_msg=case["name"])
        np.testing.assert_allclose(
            ours_out, theirs_out, rtol=1e-12, atol=1e-12, err_msg=case["name"]
        )

        curve = build(case)
        samples = np.array(case["samples"])
        times, expect = samples[:, 0], samples[:, 1]
        got = curve.evaluate(times)
        assert got.shape == times.shape
        first, last = curve.time_range
        outside = ((times < first) & (case["pre_infinity"] != "constant")) | (
            (times > last) & (case["post_infinity"] != "constant")
        )
        if first == last:
            # AnimX returns 0 for a one-key curve under non-constant infinity; Maya holds
            # the key's value.
            if LINEAR not in (case["pre_infinity"], case["post_infinity"]):
                assert np.all(got[outside] == case["keys"][0]["value"]), case["name"]
            keep = ~outside
        else:
            keep = np.ones_like(times, dtype=bool)
        tolerance = 1e-7 if case["weighted"] else 1e-9
        err = np.abs(got[keep] - expect[keep])
        assert err.max(initial=0.0) <= tolerance, (case["name"], float(err.max()))
        checked += int(keep.sum())
        for t in case.get("oracle_crashed_at", []):
            v = curve.evaluate(t)
            assert math.isfinite(v), (case["name"], t)
    assert checked > 60_000


def test_maya_2023_baseline() -> None:
    case = json.loads(shared_path("vectors", "anim", "maya2023-baseline.json").read_text())
    curve = build(case)
    samples = np.array(case["samples"])
    got = curve.evaluate(samples[:, 0])
    assert np.max(np.abs(got - samples[:, 1])) <= case["tolerance"]


@pytest.mark.parametrize("shape", [(7,), (3, 4), (2, 2, 2)])
def test_evaluate_keeps_the_shape_and_accepts_lists(shape: tuple[int, ...]) -> None:
    curve = mayaio.anim.Curve.from_arrays([0.0, 1.0, 2.0], [0.0, 1.0, 0.0], tangent="spline")
    times = np.linspace(-1.0, 3.0, int(np.prod(shape))).reshape(shape)
    got = curve.evaluate(times)
    assert got.shape == shape
    assert got.ravel().tolist() == [curve.evaluate(float(t)) for t in times.ravel()]
    assert curve.evaluate(times.ravel().tolist()).tolist() == got.ravel().tolist()
    # A non-contiguous view works too.
    assert curve.evaluate(times.reshape(-1)[::2]).tolist() == got.reshape(-1)[::2].tolist()
