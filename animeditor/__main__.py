"""``python -m animeditor`` is the same as the ``animeditor`` command."""

import sys

from animeditor.cli import main

sys.exit(main())
