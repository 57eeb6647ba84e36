"""``python -m gielis``: the same as the ``gielis`` command."""

import sys

from gielis.cli.main import main

sys.exit(main())
