#!/usr/bin/env bash
# Identify a plant FMU's autopilot (latency, channel lags, limits) as TrackingController parameters:
# builds the FMUs, then runs `uav-track identify` (python/uav_track/identify; see --help). It waits until the plant
# has settled, measures what the aircraft with its autopilot can do (turn rate / bank, climb
# rate, acceleration), sizes its ramps and turns to that, leaves out experiments that did not
# reach a steady state, refuses fits that do not describe the plant, and writes
# out/identified_autopilot.json (lags within the controller's declared ranges, plus a tighter
# envelope where the aircraft is slower than the design model, airframe.maxThrust only with
# --thrust-limit; a parameter set for
# fly-paper-scenario.sh --params) and out/identified_autopilot.png.
# Example: --plant autopilot.kind=1 --plant environment.windEast=3
# For an aircraft with its own parameter set (airframe, envelope, orbit): --params FILE.
exec bash "$(dirname "$0")/uav-track.sh" identify "$@"
