"""``python -m bogie.cli``: the ``bogie`` command."""

import sys

from bogie.cli import main

sys.exit(main())
