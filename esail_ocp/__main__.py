import sys

from esail_ocp.cli import main

sys.exit(main())
