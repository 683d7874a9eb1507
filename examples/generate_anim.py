"""Writes examples/bouncing_ball.anim with mayaio's own writer (for `make examples`).

A ball bouncing across the floor at 24 fps: translateY with weighted, fixed tangents that
leave the floor steeply and float at the top; translateX moving at constant speed
(linear, linear infinity); rotateZ rolling with auto tangents; scaleY squashing on each
contact with spline tangents; a placeholder-free, Maya-importable file.
"""

from __future__ import annotations

from pathlib import Path

import mayaio.anim

FPS = 24.0
HERE = Path(__file__).resolve().parent


def s(frame: float) -> float:
    return frame / FPS


def bouncing_ball(path: Path) -> None:
    """The bouncing ball's four curves, written as an .anim file at ``path``."""
    # Up and down twice: floor at frames 1, 13, 25; apex at 7 and 19 (cm).
    floor_tangent = (s(2.0) * 3, 40.0)  # leaves the floor steeply: a 2-frame handle
    ty = mayaio.anim.Curve(
        keys=[
            {
                "time": s(1),
                "value": 0.0,
                "type": "fixed",
                "in_tangent": (floor_tangent[0], -floor_tangent[1]),
                "out_tangent": floor_tangent,
            },
            {
                "time": s(7),
                "value": 30.0,
                "type": "flat",
                "out_weight": s(3) * 3,
                "in_weight": s(3) * 3,
            },
            {
                "time": s(13),
                "value": 0.0,
                "type": "fixed",
                "in_tangent": (floor_tangent[0], -floor_tangent[1]),
                "out_tangent": floor_tangent,
            },
            {
                "time": s(19),
                "value": 30.0,
                "type": "flat",
                "out_weight": s(3) * 3,
                "in_weight": s(3) * 3,
            },
            {
                "time": s(25),
                "value": 0.0,
                "type": "fixed",
                "in_tangent": (floor_tangent[0], -floor_tangent[1]),
                "out_tangent": floor_tangent,
            },
        ],
        weighted=True,
        post_infinity="cycle",
    )
    # Spline end tangents continue the slope, so linear infinity keeps the speed.
    tx = mayaio.anim.Curve.from_arrays(
        [s(1), s(25)], [0.0, 60.0], tangent="spline", pre_infinity="linear", post_infinity="linear"
    )
    rz = mayaio.anim.Curve.from_arrays(
        [s(1), s(7), s(13), s(19), s(25)],
        [0.0, -1.2, -2.6, -3.8, -5.2],
        tangent="auto",
        output="angular",
        post_infinity="cycleRelative",
    )
    sy = mayaio.anim.Curve.from_arrays(
        [s(0), s(1), s(2), s(12), s(13), s(14), s(24), s(25)],
        [1.0, 0.7, 1.0, 1.0, 0.7, 1.0, 1.0, 0.7],
        tangent="spline",
        output="unitless",
    )
    mayaio.anim.write(
        path,
        {"ball.translateY": ty, "ball.translateX": tx, "ball.rotateZ": rz, "ball.scaleY": sy},
        time_unit="film",
        linear_unit="cm",
        angular_unit="deg",
    )


def main() -> None:
    bouncing_ball(HERE / "bouncing_ball.anim")


if __name__ == "__main__":
    main()
