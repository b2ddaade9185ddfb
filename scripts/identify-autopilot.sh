#!/usr/bin/env bash
# Identify a plant FMU's autopilot (latency, channel lags) as TrackingController parameters:
# builds the FMUs, then runs examples/identify_autopilot.py (see --help), which writes
# out/identified_autopilot.json (a parameter set for fly-paper-scenario.sh --params) and
# out/identified_autopilot.png. Example: --plant autopilot.kind=1 --plant environment.windEast=3
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash scripts/python-env.sh
cargo run --release --quiet -p fmu-build
.venv/bin/python examples/identify_autopilot.py "$@"
