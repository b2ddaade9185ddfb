#!/usr/bin/env python3
"""What a plant's autopilot does by itself in a steady turn: constant airspeed and altitude
commands, the course command turning at a constant rate (led by --course-lag, so that the
aircraft turns at that rate), and how far the altitude and the airspeed wander.

    .venv/bin/python examples/steady_turn.py --fmu target/fmu/JsbsimPlant.fmu \\
        --params scenarios/jsbsim_c172x.json --turn-rate 0.05625 --course-lag 4.5

Prints the altitude and airspeed every --every s, and their mean and peak to peak after
--settle s. With --turn-rate 0 the aircraft flies straight (the same commands). This is the
disturbance d of docs/autopilot-compensation.md (C12): what the altitude hold does under
constant commands, which no lead of the commands reaches.
"""

from __future__ import annotations

import argparse
import math
import os
import sys

import numpy as np

from uav_track.arguments import assignment
from uav_track.master import FMICallException, Slave
from uav_track.parameter_sets import ParameterSetError, read_parameter_set


def number(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text} is not a finite number")
    return value


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--fmu", required=True, help="plant FMU with our interface names")
    parser.add_argument("--params", help="parameter set whose plant section starts the plant")
    parser.add_argument("--turn-rate", type=number, default=0.05625, help="course rate, rad/s (default 45/800)")
    parser.add_argument("--course-lag", type=number, default=0.0,
                        help="s the course command is held ahead of the turn (the course channel's lag)")
    parser.add_argument("--duration", type=number, default=600.0, help="s (default 600)")
    parser.add_argument("--settle", type=number, default=200.0, help="s left out of the statistics (default 200)")
    parser.add_argument("--every", type=number, default=25.0, help="print interval, s (default 25)")
    parser.add_argument("--step", type=number, default=0.2, help="communication step, s")
    parser.add_argument("--plant", type=assignment, action="append", metavar="NAME=VALUE", default=[],
                        help="a plant start value beyond the parameter set's, e.g. autothrottle.ki=0; repeatable")
    args = parser.parse_args(argv)
    if not os.path.isfile(args.fmu):
        parser.error(f"--fmu {args.fmu}: no such file")
    if not (0 < args.step and args.settle < args.duration):
        parser.error("need --step > 0 and --settle < --duration")
    try:
        start = read_parameter_set(args.params).plant if args.params else {}
    except ParameterSetError as error:
        parser.error(str(error))
    for name, value in args.plant:
        try:
            start[name] = number(value)
        except (ValueError, argparse.ArgumentTypeError):
            parser.error(f"--plant {name}={value}: the value is not a finite number")
    n = int(round(args.duration / args.step))
    t = np.arange(1, n + 1) * args.step
    altitude, airspeed = np.empty(n), np.empty(n)
    try:
        with Slave(args.fmu, "plant") as plant:
            plant.initialize(start, 0.0, n * args.step)
            v0, h0, c0 = plant.get("airspeed"), plant.get("altitude"), plant.get("course")
            for k in range(n):
                course = c0 + args.turn_rate * ((k + 0.5) * args.step + args.course_lag)
                plant.set_many({"command.airspeed": v0, "command.altitude": h0, "command.course": course})
                plant.do_step(k * args.step, args.step)
                altitude[k], airspeed[k] = plant.get("altitude"), plant.get("airspeed")
    except FMICallException as error:
        print(f"{args.fmu}: {error}", file=sys.stderr)
        return 1
    every = max(1, int(round(args.every / args.step)))
    print(f"commands: airspeed {v0:.2f} m/s, altitude {h0:.1f} m, course turning at {args.turn_rate:g} rad/s")
    print("altitude every %g s: %s" % (args.every, " ".join(f"{h:.1f}" for h in altitude[every - 1::every])))
    later = t >= args.settle
    print(f"after {args.settle:g} s: altitude mean {altitude[later].mean():.1f} m, peak to peak "
          f"{np.ptp(altitude[later]):.1f} m; airspeed mean {airspeed[later].mean():.2f} m/s, peak to peak "
          f"{np.ptp(airspeed[later]):.2f} m/s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
