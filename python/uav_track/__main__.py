"""``python -m uav_track``: the console script ``uav-track``."""

import sys

from uav_track.cli import main

sys.exit(main())
