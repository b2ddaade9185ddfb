#!/usr/bin/env bash
# The main job: build both FMUs, fly the paper's scenario (Sun, Beard, Pack, Section III)
# through fmpy, print the tracking figures and write the plot and CSV (default: out/).
# Options are passed to `uav-track fly` (python/uav_track/fly.py; see --help).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash scripts/python-env.sh
cargo run --release --quiet -p fmu-build
.venv/bin/uav-track fly "$@"
