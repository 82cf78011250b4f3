"""``python -m poiseuille_control``."""

import sys

from .cli import main

sys.exit(main())
