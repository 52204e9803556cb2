"""``python -m service.cli``: ``affirl`` without its console script."""

import sys

from service.cli import main

sys.exit(main())
