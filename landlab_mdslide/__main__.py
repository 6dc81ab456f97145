"""Run the ``mdslide`` command as ``python -m landlab_mdslide``."""

import sys

from .cli import main

sys.exit(main())
