"""``python -m simlemma_app`` runs the ``simlemma`` command line (importing the module runs
nothing)."""

import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
