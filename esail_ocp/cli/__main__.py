"""``python -m esail_ocp.cli``: the ``esail-ocp`` command."""

import sys

from esail_ocp.cli.main import main

sys.exit(main())
