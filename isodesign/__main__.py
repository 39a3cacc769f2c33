"""``python -m isodesign``: the command line, as the ``isodesign`` console script."""

import sys

from isodesign.cli.app import main

sys.exit(main())
