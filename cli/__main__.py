"""``python -m gielis.cli``: the same as the ``gielis`` command."""

import sys

from .main import main

sys.exit(main())
