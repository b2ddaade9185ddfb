#!/usr/bin/env bash
# The main job: build both FMUs, fly the paper's scenario (Sun, Beard, Pack, Section III)
# through fmpy, print the tracking figures and write the plot and CSV (default: out/).
# Options are passed to examples/fly_paper_scenario.py (see --help).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash scripts/python-env.sh
cargo run --release --quiet -p fmu-build
.venv/bin/python examples/fly_paper_scenario.py "$@"
