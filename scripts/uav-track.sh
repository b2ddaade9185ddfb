#!/usr/bin/env bash
# Builds the FMUs (fmu-build) and the Python environment (python-env.sh), then runs
# `uav-track "$@"` from the repository root: what the wrappers fly-paper-scenario.sh,
# identify-autopilot.sh and campaign.sh do with their command.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash scripts/python-env.sh
cargo run --release --quiet -p fmu-build
.venv/bin/uav-track "$@"
