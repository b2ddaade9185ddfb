#!/usr/bin/env python3
"""The main job as a script: the paper's scenario flown through the package's master.

The same as ``uav-track fly`` (``scripts/fly-paper-scenario.sh``, which builds the FMUs first);
the options are those of :func:`uav_track.fly.main` (``--help``). Needs the package installed
(``bash scripts/python-env.sh``), then::

    .venv/bin/python examples/fly_paper_scenario.py --wind 5 --out out/windy
"""

import sys

from uav_track import fly

if __name__ == "__main__":
    sys.exit(fly.main())
