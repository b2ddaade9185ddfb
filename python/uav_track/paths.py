"""The checkout the package belongs to.

The package is installed from ``python/`` of a checkout in editable mode
(``scripts/python-env.sh``), so its defaults -- the FMUs in ``target/fmu``, the output folder
``out/``, the parameter sets in ``scenarios/`` -- are that checkout's files.
"""

import os

#: The checkout's root folder (``python/uav_track/`` is two levels below it).
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
