"""``python -m fuzzynsb``."""

import sys

from fuzzynsb.cli import main

sys.exit(main())
