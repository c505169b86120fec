"""``python -m vep_exact`` runs the ``vep`` command line."""

import sys

from .cli import main

sys.exit(main())
