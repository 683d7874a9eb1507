"""The ``mayaio`` console script: runs the Rust command line in-process."""

from __future__ import annotations

import signal
import sys

from . import _native


def main() -> None:
    # Let Ctrl-C and a closed pipe end the command the way they end a native binary.
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    if hasattr(signal, "SIGPIPE"):
        signal.signal(signal.SIGPIPE, signal.SIG_DFL)
    sys.stdout.flush()
    code = _native.run_cli(["mayaio", *sys.argv[1:]])
    sys.exit(code)


if __name__ == "__main__":
    main()
