"""PEP 517 build backend: maturin's, plus the native ``mayaio`` binary in the wheel.

The wheel maturin builds holds the Python package and its extension module. This backend
then builds the ``mayaio`` command itself (the Rust binary of ``crates/mayaio-cli``) with
maturin's ``bin`` bindings, in the same mode (``MATURIN_PEP517_ARGS``: ``--zig``,
``--compatibility manylinux2014``, a ``--target``), and adds it to the wheel as
``mayaio-<version>.data/scripts/mayaio`` (``mayaio.exe`` on Windows), which installers put
next to ``python`` -- the way ruff and uv ship theirs. The installed ``mayaio`` command is
then the native binary (about 2 ms to start instead of about 140 ms through a Python
console script); ``python -m mayaio`` runs the same command line in-process.

Everything else (sdists, metadata, editable installs) is maturin's own.
"""

from __future__ import annotations

import base64
import hashlib
import os
import shutil
import stat
import subprocess
import sys
import tempfile
import zipfile

from maturin import (  # the PEP 517 hooks this backend does not change
    build_editable,
    build_sdist,
    get_maturin_pep517_args,
    get_requires_for_build_editable,
    get_requires_for_build_sdist,
    get_requires_for_build_wheel,
    prepare_metadata_for_build_editable,
    prepare_metadata_for_build_wheel,
)
from maturin import build_wheel as _maturin_build_wheel

__all__ = [
    "build_editable",
    "build_sdist",
    "build_wheel",
    "get_requires_for_build_editable",
    "get_requires_for_build_sdist",
    "get_requires_for_build_wheel",
    "prepare_metadata_for_build_editable",
    "prepare_metadata_for_build_wheel",
]

_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
_CLI_MANIFEST = os.path.join(_ROOT, "crates", "mayaio-cli", "Cargo.toml")


def _bin_name() -> str:
    return "mayaio.exe" if sys.platform == "win32" else "mayaio"


# The build options that apply to the binary as to the extension (features do not).
_SHARED_FLAGS = {"--zig", "--release"}
_SHARED_OPTIONS = {"--compatibility", "--manylinux", "--target", "--profile"}


def _binary_args(config_settings) -> list[str]:
    args = get_maturin_pep517_args(config_settings)
    out: list[str] = []
    i = 0
    while i < len(args):
        a = args[i]
        name = a.split("=", 1)[0]
        if a in _SHARED_FLAGS:
            out.append(a)
        elif name in _SHARED_OPTIONS:
            if "=" in a:
                out.append(a)
            elif i + 1 < len(args):
                out += [a, args[i + 1]]
                i += 1
        i += 1
    if not any(a.startswith(("--profile", "--release")) for a in out):
        out.append("--release")
    if not any(a.startswith(("--compatibility", "--manylinux")) for a in out):
        out += ["--compatibility", "off"]
    return out


def _build_binary(tmp: str, config_settings) -> str:
    """Builds the mayaio binary through maturin's bin bindings; returns its path."""
    cmd = [
        "maturin",
        "build",
        "--bindings",
        "bin",
        "--manifest-path",
        _CLI_MANIFEST,
        "--out",
        tmp,
        *_binary_args(config_settings),
    ]
    subprocess.run(cmd, check=True, stdout=sys.stderr)
    wheels = [f for f in os.listdir(tmp) if f.endswith(".whl")]
    if len(wheels) != 1:
        raise RuntimeError(f"expected one mayaio-cli wheel in {tmp}, found {wheels}")
    with zipfile.ZipFile(os.path.join(tmp, wheels[0])) as z:
        for info in z.infolist():
            parts = info.filename.split("/")
            is_script = len(parts) == 3 and parts[0].endswith(".data") and parts[1] == "scripts"
            if is_script and parts[2] == _bin_name():
                out = os.path.join(tmp, _bin_name())
                with z.open(info) as src, open(out, "wb") as dst:
                    shutil.copyfileobj(src, dst)
                return out
    raise RuntimeError(f"no {_bin_name()} in {wheels[0]}")


def _record_hash(data: bytes) -> str:
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=")
    return "sha256=" + digest.decode("ascii")


def _add_binary(wheel: str, binary: str) -> None:
    """Adds the binary to the wheel's scripts and to its RECORD."""
    with open(binary, "rb") as f:
        data = f.read()
    with zipfile.ZipFile(wheel) as z:
        names = z.namelist()
        dist_info = next(n.split("/")[0] for n in names if n.split("/")[0].endswith(".dist-info"))
        prefix = dist_info[: -len(".dist-info")]
        target = f"{prefix}.data/scripts/{_bin_name()}"
        record_name = f"{dist_info}/RECORD"
        entries = [(i, z.read(i.filename)) for i in z.infolist()]
    tmp = wheel + ".tmp"
    with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as out:
        for info, content in entries:
            if info.filename == target:
                continue
            if info.filename == record_name:
                lines = [
                    line
                    for line in content.decode("utf-8").splitlines()
                    if line and not line.startswith(target + ",")
                ]
                lines.insert(len(lines) - 1, f"{target},{_record_hash(data)},{len(data)}")
                content = ("\n".join(lines) + "\n").encode("utf-8")
            out.writestr(info, content)
        info = zipfile.ZipInfo(target, date_time=(1980, 1, 1, 0, 0, 0))
        info.external_attr = (stat.S_IFREG | 0o755) << 16
        info.compress_type = zipfile.ZIP_DEFLATED
        out.writestr(info, data)
    os.replace(tmp, wheel)


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    name = _maturin_build_wheel(wheel_directory, config_settings, metadata_directory)
    with tempfile.TemporaryDirectory() as tmp:
        _add_binary(os.path.join(wheel_directory, name), _build_binary(tmp, config_settings))
    return name
