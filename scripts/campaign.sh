#!/usr/bin/env bash
# Robustness campaigns on Dask: build both FMUs and the Python environment, then run
# `uav-track campaign` (python/uav_track/campaign; subcommands run, check, report; see --help), e.g.
#   bash scripts/campaign.sh run examples/campaign_winds.toml
#   bash scripts/campaign.sh report out/campaign/campaign_winds.csv
exec bash "$(dirname "$0")/uav-track.sh" campaign "$@"
