"""mayaio.mov and `mayaio mov`: channel files to and from curves."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import mayaio
import mayaio.anim
import mayaio.mov
from conftest import run_mayaio

DATA = Path(__file__).resolve().parent.parent / "crates" / "mayaio" / "tests" / "anim_data"


def test_read_write_exact_and_with_precision(tmp_path: Path) -> None:
    data = np.array([[1.0, 0.0, 0.1], [1 / 3, -2.5e-7, 36.0]])
    path = tmp_path / "a.mov"
    mayaio.mov.write(path, data)
    np.testing.assert_array_equal(mayaio.mov.read(path), data)
    assert mayaio.mov.to_bytes(data, precision=3).splitlines()[1] == b"0.333 -0.00000025 36"
    assert mayaio.mov.read(b"").shape == (0, 0)


def test_errors_are_located() -> None:
    with pytest.raises(mayaio.FormatError) as err:
        mayaio.mov.read(b"1 2 3\n4 5\n")
    assert (err.value.line, err.value.column) == (2, 1)
    with pytest.raises(mayaio.FormatError) as err:
        mayaio.mov.read(b"1 2\n3 four\n")
    assert (err.value.line, err.value.column, err.value.offset) == (2, 3, 6)


def test_curves_from_columns_and_back() -> None:
    data = np.array([[0.0, 90.0], [2.0, 45.0], [4.0, 0.0]])
    curves = mayaio.mov.to_curves(data, ["linear", "angular"], start=10, time_unit="ntsc")
    assert curves[1].output == "angular"
    np.testing.assert_allclose(curves[1].values, np.radians(data[:, 1]))
    np.testing.assert_allclose(curves[0].times, [10 / 30, 11 / 30, 12 / 30])
    rows = mayaio.mov.sample(curves, [10, 10.5, 12], time_unit="ntsc")
    np.testing.assert_allclose(rows, [[0, 90], [1, 67.5], [4, 0]])


def test_cli_export_import_round_trip(tmp_path: Path) -> None:
    mov = tmp_path / "chain.mov"
    channels = tmp_path / "chain.channels"
    r = run_mayaio(
        "mov",
        "export",
        DATA / "joint_chain.anim",
        "-o",
        mov,
        "--frames",
        "1:30",
        "--channel-list",
        channels,
    )
    assert r.returncode == 0, r.stderr
    data = mayaio.mov.read(mov)
    assert data.shape == (30, 4)
    f = mayaio.anim.read(DATA / "joint_chain.anim")
    np.testing.assert_allclose(
        data[:, 1], f.evaluate("joint1.rotateZ", np.arange(1, 31)), rtol=1e-14
    )
    back = tmp_path / "back.anim"
    r = run_mayaio(
        "mov",
        "import",
        mov,
        "-o",
        back,
        "--channels-file",
        channels,
        "--time-unit",
        "ntsc",
        "--outputs",
        "angular,angular,angular,linear",
        "--tangent",
        "linear",
    )
    assert r.returncode == 0, r.stderr
    g = mayaio.anim.read(back)
    assert list(g.curves) == channels.read_text().split()
    np.testing.assert_allclose(
        g.evaluate("joint1.rotateZ", np.arange(1, 31)), data[:, 1], rtol=1e-12, atol=1e-12
    )
    r = run_mayaio("mov", "info", mov, "--json")
    assert r.returncode == 0 and b'"rows": 30' in r.stdout
    r = run_mayaio("mov", "import", mov, "-o", back, "--channels", "a.tx")
    assert r.returncode == 2 and b"1 channels named" in r.stderr
    (tmp_path / "bad.mov").write_text("1 2\n3\n")
    r = run_mayaio("mov", "info", tmp_path / "bad.mov")
    assert r.returncode == 1 and b"bad.mov:2:1" in r.stderr
