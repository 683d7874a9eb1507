"""``python -m mayaio ...``: the ``mayaio`` command line, in-process."""

from mayaio._cli import main

main()
