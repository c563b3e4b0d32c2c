"""``python -m flight_apps.fly SCENARIO`` runs the ``fly`` console script."""

import sys

from flight_apps.fly.cli import main

sys.exit(main())
