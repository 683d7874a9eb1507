"""The committed examples are exactly what examples/generate.py writes today."""

from __future__ import annotations

import runpy
import shutil
from pathlib import Path

from conftest import ROOT


def test_examples_regenerate_byte_for_byte(tmp_path: Path) -> None:
    src = ROOT / "examples"
    work = tmp_path / "examples"
    shutil.copytree(src, work)
    generated = {p.name for p in src.iterdir() if p.suffix not in {".py", ".sh", ".md"}}
    assert generated, "no example files"
    for name in generated:
        (work / name).unlink()
    runpy.run_path(str(work / "generate.py"), run_name="__main__")
    for name in sorted(generated):
        assert (work / name).read_bytes() == (src / name).read_bytes(), name
