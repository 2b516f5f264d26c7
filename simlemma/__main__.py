"""``python -m simlemma``: runs the ``simlemma`` command (:func:`simlemma_app.cli.main`).

An entry shim, not part of the theory library. It is the one module of ``simlemma/`` that
imports the application layer above it, so that ``python -m simlemma`` does what the
``simlemma`` script does; ``tests/test_layers.py`` exempts exactly this import of this module
(``ENTRY_SHIMS``) and fails on any other upward import, and on any module that imports the shim.
"""

import sys

if __name__ == "__main__":
    from simlemma_app.cli import main

    sys.exit(main())
