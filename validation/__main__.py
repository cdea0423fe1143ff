"""``python -m validation``: the same as the ``rmp-pin`` command."""

import sys

from validation.cli.main import main

sys.exit(main())
