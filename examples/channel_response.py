#!/usr/bin/env python3
"""How a plant's autopilot follows a sinusoidal command on one channel, at one frequency.

Flies a plant FMU alone (through uav_track.master) from its trimmed start, holding two channels
at their trim commands and moving the third, ``--channel`` (airspeed, altitude or course), as
``trim + A sin(w t)``; after the transient it fits the response and prints the channel's gain
and phase at w, the first-order lag T whose phase that is (tan(phase) = -w T) and the gain such
a lag would have, and how far the two other channels move (cross-coupling). A first-order lead
(docs/autopilot-compensation.md (C5)) inverts the channel at w only if the two gains agree.

    .venv/bin/python examples/channel_response.py --fmu target/fmu/JsbsimPlant.fmu \\
        --params scenarios/jsbsim_c172x.json --channel airspeed --amplitude 5 --omega 0.056

The default w is a turn rate's frequency: an orbit of radius R at ground speed V repeats at V/R.
Bad arguments get one line and exit status 2; a plant that fails, one line and status 1.
"""

from __future__ import annotations

import argparse
import math
import os
import sys

import numpy as np

from uav_track.master import FMICallException, Slave
from uav_track.parameter_sets import ParameterSetError, read_parameter_set

CHANNELS = {"airspeed": "command.airspeed", "altitude": "command.altitude", "course": "command.course"}


def positive(text: str) -> float:
    value = float(text)
    if not (math.isfinite(value) and value > 0.0):
        raise argparse.ArgumentTypeError(f"{text} is not a positive number")
    return value


def respond(fmu: str, plant_start: dict, channel: str, amplitude: float, omega: float,
            step: float, periods: float) -> dict:
    """Flies the plant; returns the gain and phase (deg) of `channel` at `omega` and the
    peak-to-peak motion of the other channels after the first period."""
    duration = periods * 2.0 * math.pi / omega
    n = int(round(duration / step))
    with Slave(fmu, "plant") as plant:
        plant.initialize(plant_start, 0.0, n * step)
        trim = {"airspeed": plant.get("airspeed"), "altitude": plant.get("altitude"),
                "course": plant.get("course")}
        t = np.arange(1, n + 1) * step
        y = {name: np.empty(n) for name in CHANNELS}
        for k in range(n):
            commands = {CHANNELS[c]: trim[c] for c in CHANNELS}
            # The command held over [t_k, t_k + h] is its value at the middle of the step.
            commands[CHANNELS[channel]] += amplitude * math.sin(omega * (k + 0.5) * step)
            plant.set_many(commands)
            plant.do_step(k * step, step)
            for name in CHANNELS:
                y[name][k] = plant.get(name)
    settled = t >= 2.0 * math.pi / omega
    moved = y[channel][settled] - trim[channel]
    if channel == "course":
        moved = np.unwrap(y[channel][settled]) - trim[channel]
    basis = np.column_stack([np.sin(omega * t[settled]), np.cos(omega * t[settled]), np.ones(settled.sum())])
    (s, c, bias), *_ = np.linalg.lstsq(basis, moved, rcond=None)
    others = {name: float(np.ptp(y[name][settled])) for name in CHANNELS if name != channel}
    return {"gain": math.hypot(s, c) / amplitude, "phase": math.degrees(math.atan2(c, s)),
            "bias": float(bias), "others": others}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--fmu", required=True, help="plant FMU with our interface names")
    parser.add_argument("--params", help="parameter set whose plant section starts the plant")
    parser.add_argument("--channel", choices=sorted(CHANNELS), required=True)
    parser.add_argument("--amplitude", type=positive, required=True, help="A, in the channel's unit (rad for course)")
    parser.add_argument("--omega", type=positive, default=0.056, help="w, rad/s (default 0.056: 45 m/s on 800 m)")
    parser.add_argument("--step", type=positive, default=0.2, help="communication step, s")
    parser.add_argument("--periods", type=positive, default=4.0, help="periods flown (the first is not fitted)")
    args = parser.parse_args(argv)
    if not os.path.isfile(args.fmu):
        parser.error(f"--fmu {args.fmu}: no such file")
    try:
        start = read_parameter_set(args.params).plant if args.params else {}
    except ParameterSetError as error:
        parser.error(str(error))
    try:
        r = respond(args.fmu, start, args.channel, args.amplitude, args.omega, args.step, args.periods)
    except FMICallException as error:
        print(f"{args.fmu}: {error}", file=sys.stderr)
        return 1
    lag = -math.tan(math.radians(r["phase"])) / args.omega
    print(f"{args.channel} at w = {args.omega:g} rad/s, amplitude {args.amplitude:g}: gain {r['gain']:.3f}, "
          f"phase {r['phase']:.1f} deg, offset {r['bias']:.2f}")
    print(f"  a first-order lag with this phase: T = {lag:.1f} s, gain {1.0 / abs(1 + 1j * args.omega * lag):.3f}")
    print("  the other channels move (peak to peak): "
          + ", ".join(f"{name} {value:.2f}" for name, value in r["others"].items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
