#!/usr/bin/env python3
"""Writes tangent_shapes.json: tangent vectors for the degenerate key shapes real curves
are full of (a key equal to a neighbour, plateaus), which Autodesk's AnimX vectors never
hold, plus two curves whose tangents Maya itself stored in scenes.

Run from this folder: python3 gen_tangent_shapes.py > tangent_shapes.json

Each case says where its expected values come from:

- "rule": this script's own implementation of the documented rules (mayaio::anim::tangents),
  written independently of the Rust code. For a key equal to a neighbour every clamping type
  (auto, autoMix, autoEase, clamped, plateau) is flat: that is what Maya stored for all 161
  such keys seen in 21 public scenes (issue 15). Spline keeps the neighbours' chord.
- "maya-stored": the slope of the tangent vector Maya wrote (.kix/.kiy or .kox/.koy) in a
  public scene of ../shared/corpus (named in "source"); keys Maya stored nothing for are null.

Times are seconds, values internal units. "slopes" are [in, out] per key (value per second),
"samples" are [time, value] pairs of the non-weighted Hermite curve through the keys.
"""

import json

CLAMPING = ["auto", "automix", "autoease", "clamped", "plateau"]


def one_sided(keys, i):
    t, v = keys[i]
    prev = (v - keys[i - 1][1]) / (t - keys[i - 1][0]) if i > 0 else None
    nxt = (keys[i + 1][1] - v) / (keys[i + 1][0] - t) if i + 1 < len(keys) else None
    return prev, nxt


def slope(kind, keys, i):
    """The tangent slope of key i for a computed type (same on both sides here)."""
    prev, nxt = one_sided(keys, i)
    if prev is None or nxt is None:
        if kind == "spline":
            return prev if nxt is None else nxt
        if kind == "clamped":
            return None  # Maya's end keys of clamped curves: no evidence, not asserted
        return 0.0  # the auto family and plateau are flat at the ends
    t, v = keys[i]
    (pt, pv), (nt, nv) = keys[i - 1], keys[i + 1]
    chord = (nv - pv) / (nt - pt)
    if kind == "spline":
        return chord
    if prev == 0.0 or nxt == 0.0 or (prev > 0) != (nxt > 0):
        return 0.0  # equal to a neighbour, or an extremum
    if kind == "auto":
        s = chord
    elif kind in ("automix", "autoease"):
        c = 0.0 if kind == "automix" else -0.5
        f = (t - pt) / (nt - pt)
        u = f - 0.5
        g = 0.5 + u * (1.0 - c + 4.0 * c * u * u)
        s = prev + g * (nxt - prev)
    elif kind == "clamped":
        if abs(pv - v) <= 0.05 or abs(nv - v) <= 0.05:
            return 0.0
        return chord
    else:
        return None  # plateau between distinct neighbours: not asserted here
    lo, hi = sorted((3.0 * prev, 3.0 * nxt))
    bound = min(abs(lo), abs(hi))
    return max(-bound, min(bound, s))


def hermite(keys, slopes, t):
    for i in range(len(keys) - 1):
        (t0, v0), (t1, v1) = keys[i], keys[i + 1]
        if t0 <= t <= t1:
            dt = t1 - t0
            s = (t - t0) / dt
            m0, m1 = slopes[i][1], slopes[i + 1][0]
            h00 = 2 * s**3 - 3 * s**2 + 1
            h10 = s**3 - 2 * s**2 + s
            h01 = -2 * s**3 + 3 * s**2
            h11 = s**3 - s**2
            return h00 * v0 + h10 * dt * m0 + h01 * v1 + h11 * dt * m1
    raise ValueError(t)


SHAPES = {
    "descent into a hold (issue 15: -4.32 at frame 14 before the fix)": [
        (0.0, 10.0),
        (10.0, 0.0),
        (20.0, 0.0),
    ],
    "ascent into a hold": [(0.0, -10.0), (10.0, 0.0), (20.0, 0.0)],
    "hold, then ascent": [(0.0, 0.0), (10.0, 0.0), (20.0, 10.0)],
    "hold, then descent": [(0.0, 0.0), (10.0, 0.0), (20.0, -10.0)],
    "plateau of three": [(0.0, 5.0), (10.0, 5.0), (20.0, 5.0)],
    "long hold between ramps": [(0.0, 3.0), (1.0, 1.0), (2.0, 1.0), (3.0, 1.0), (4.0, 2.0)],
    "hold at a maximum, uneven spacing": [(0.0, 0.0), (0.5, 4.0), (3.0, 4.0), (3.25, -1.0)],
}


def rule_cases():
    for name, keys in SHAPES.items():
        for kind in CLAMPING + ["spline"]:
            slopes = [[slope(kind, keys, i)] * 2 for i in range(len(keys))]
            case = {
                "name": f"{kind}: {name}",
                "source": "rule",
                "weighted": False,
                "keys": [
                    {"time": t, "value": v, "in_type": kind, "out_type": kind} for t, v in keys
                ],
                "slopes": slopes,
            }
            if all(s is not None for pair in slopes for s in pair):
                t0, t1 = keys[0][0], keys[-1][0]
                times = [t0 + (t1 - t0) * j / 16 for j in range(17)]
                case["samples"] = [[t, hermite(keys, slopes, t)] for t in times]
            yield case


def maya_cases():
    film = 1.0 / 24.0
    # corpus/ma-anim/WonderMediaProductions+Maya2glTF/maya/scenes/complex/ComplexAnim1.ma,
    # animCurveTU character_set_blendShape1_target5 (film): key 0 fixed, the rest auto.
    ktv = [(1, 0), (10, 1), (20, 0), (30, -1), (40, 0)]
    stored = [None, (1.0, 0.0), (0.38461538461538458, -0.92307692307692313), (1.0, 0.0), (1.0, 0.0)]
    yield {
        "name": "auto: blend-shape weight wave (Maya 2017)",
        "source": "maya-stored: corpus/ma-anim/WonderMediaProductions+Maya2glTF/maya/scenes/"
        "complex/ComplexAnim1.ma character_set_blendShape1_target5",
        "weighted": False,
        "keys": [
            {
                "time": f * film,
                "value": v,
                "in_type": "fixed" if i == 0 else "auto",
                "out_type": "fixed" if i == 0 else "auto",
                "in_tangent": [1.0, 0.0],
                "out_tangent": [1.0, 0.0],
            }
            for i, (f, v) in enumerate(ktv)
        ],
        "slopes": [None if s is None else [s[1] / s[0]] * 2 for s in stored],
    }
    # corpus/ma/maya-usd/test/testSamples/rhino_rig/anim_001.ma,
    # rt_ft_scapular_002_cnt_translateY (film): keys 0-2 auto (nothing stored), 3 fixed, 4-5 auto.
    ktv = [
        (2.0, 0.0),
        (11.0, -12.482668032265932),
        (28.0, -20.758761145906021),
        (36.0, -20.758761145906021),
        (48.0, -5.5260579504243736),
        (72.0, 0.0),
    ]
    types = ["auto", "auto", "auto", "fixed", "auto", "auto"]
    stored = [None, None, None, None, (0.072070740344926665, 0.99739952295263012), (1.0, 0.0)]
    yield {
        "name": "auto: rig control after a held key (Maya 2017)",
        "source": "maya-stored: corpus/ma/maya-usd/test/testSamples/rhino_rig/anim_001.ma "
        "rt_ft_scapular_002_cnt_translateY",
        "weighted": False,
        "keys": [
            {
                "time": f * film,
                "value": v,
                "in_type": kind,
                "out_type": kind,
                "in_tangent": [1.0, 0.0],
                "out_tangent": [1.0, 0.0],
            }
            for (f, v), kind in zip(ktv, types)
        ],
        "slopes": [None if s is None else [s[1] / s[0]] * 2 for s in stored],
    }


def main():
    print(
        json.dumps(
            {
                "about": __doc__.strip().splitlines()[0],
                "generator": "crates/mayaio/tests/anim_data/gen_tangent_shapes.py",
                "cases": list(rule_cases()) + list(maya_cases()),
            },
            indent=1,
        )
    )


if __name__ == "__main__":
    main()
