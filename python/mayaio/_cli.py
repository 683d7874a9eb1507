"""``python -m mayaio``: runs the Rust command line in-process.

The installed ``mayaio`` command is the native binary itself (it starts in about 2 ms;
this module pays the Python interpreter's start first). Both run the same code.
"""

from __future__ import annotations

import os
import signal
import sys
import sysconfig
from typing import List, Optional

from . import _native


def native_binary() -> Optional[str]:
    """The native ``mayaio`` binary installed with this package, if there is one."""
    name = "mayaio.exe" if sys.platform == "win32" else "mayaio"
    candidates = [
        os.path.join(sysconfig.get_path("scripts"), name),
        os.path.join(os.path.dirname(sys.executable), name),
    ]
    for c in candidates:
        if os.path.isfile(c) and os.access(c, os.X_OK):
            return c
    return None


def worker_program() -> List[str]:
    """What ``mayaio batch`` runs as its worker processes from here: the native binary, or
    this interpreter with ``-m mayaio``."""
    native = native_binary()
    return [native] if native else [sys.executable, "-m", "mayaio"]


def main() -> None:
    # Let Ctrl-C and a closed pipe end the command the way they end a native binary.
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    if hasattr(signal, "SIGPIPE"):
        signal.signal(signal.SIGPIPE, signal.SIG_DFL)
    sys.stdout.flush()
    _native.set_worker_program(worker_program())
    code = _native.run_cli(["mayaio", *sys.argv[1:]])
    sys.exit(code)


if __name__ == "__main__":
    main()
