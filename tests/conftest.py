"""Shared test helpers: the shared corpus, and running the ``mayaio`` command."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SHARED = Path(os.environ.get("MAYAIO_SHARED", ROOT.parent / "shared")).resolve()
REQUIRE_SHARED = os.environ.get("MAYAIO_REQUIRE_SHARED") == "1"


def shared_path(*parts: str) -> Path:
    """A path inside ../shared; skips (or fails under MAYAIO_REQUIRE_SHARED=1) if absent."""
    path = SHARED.joinpath(*parts)
    if not path.exists():
        message = (
            f"shared test data not found at {path}; set MAYAIO_SHARED to the folder "
            "that holds corpus/ and vectors/"
        )
        if REQUIRE_SHARED:
            pytest.fail(message)
        pytest.skip(message)
    return path


@pytest.fixture(scope="session")
def shared() -> Path:
    return shared_path()


def mayaio_exe() -> list[str]:
    """The installed console script, or the module as a fallback."""
    exe = shutil.which("mayaio", path=str(Path(sys.executable).parent))
    return [exe] if exe else [sys.executable, "-m", "mayaio._cli"]


def run_mayaio(
    *args: str | os.PathLike[str], input: bytes | None = None
) -> subprocess.CompletedProcess[bytes]:
    """Runs ``mayaio`` with ``args``; returns the completed process (never raises on exit code)."""
    return subprocess.run(
        [*mayaio_exe(), *map(str, args)],
        input=input,
        capture_output=True,
        timeout=600,
    )
