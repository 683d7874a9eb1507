"""``python -m mayaio ...``: the ``mayaio`` command line, in-process."""

from mayaio._cli import main

if __name__ == "__main__":  # importing the module (stubtest, docs tools) runs nothing
    main()
