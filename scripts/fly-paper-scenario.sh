#!/usr/bin/env bash
# The main job: build both FMUs, fly the paper's scenario (Sun, Beard, Pack, Section III)
# through fmpy, print the tracking figures and write the plot and CSV (default: out/).
# Options are passed to `uav-track fly` (python/uav_track/fly.py; see --help).
exec bash "$(dirname "$0")/uav-track.sh" fly "$@"
