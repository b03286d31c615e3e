"""``python -m rbk_sym``: the same as the ``rbk-sym`` command."""

import sys

from rbk_sym.cli import main

if __name__ == "__main__":  # not when a worker process re-imports the main module
    sys.exit(main())
