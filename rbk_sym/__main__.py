"""``python -m rbk_sym``: the same as the ``rbk-sym`` command."""

import sys

from rbk_sym.cli import main

sys.exit(main())
