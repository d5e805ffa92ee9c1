"""``python -m bvkit``: the command line (see bvkit.cli)."""

import sys

from bvkit.cli import main

sys.exit(main())
