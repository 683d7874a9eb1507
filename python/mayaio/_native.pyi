"""Type stubs for the native extension ``mayaio._native``."""

from typing import Optional

__version__: str

class FormatError(ValueError):
    source: Optional[str]
    offset: int
    line: Optional[int]
    column: Optional[int]
    expected: Optional[str]
    found: Optional[str]

def run_cli(args: list[str]) -> int: ...
