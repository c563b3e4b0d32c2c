"""``python -m flight_apps.campaign FILE`` = ``flight-campaign FILE``."""

import sys

from flight_apps.campaign.cli import main

if __name__ == "__main__":
    sys.exit(main())
