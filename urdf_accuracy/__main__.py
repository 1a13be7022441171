"""``python -m urdf_accuracy``: the command line."""

import sys

from .cli import main

sys.exit(main())
