#!/usr/bin/env python3
"""The identify command's checks of the altitude outer loops (uav_track.identify.altitude_loop) for
chosen gains on any plant FMU, closed around the aircraft alone (commands recomputed every
0.2 s): a 5 m step of the altitude reference with the loop open and closed -- proportional,
(C12), h_c = r + k (r - h), for each --gains k; integral, (C13), h_c = r + k_I ∫ (r - h) dt, for
each --integral-gains k_I -- printing the overshoot and how much the altitude still moves over
the step's second half, and whether the identify command would accept the loop; then the steady
turn at --turn-rate (commands held, the course led by --course-lag s) open and with each k_I
closed, printing the altitude's largest excursion from the trim.

    .venv/bin/python examples/altitude_loop_check.py --fmu target/fmu/JsbsimPlant.fmu \\
        --params scenarios/jsbsim_c172x.json --gains 1 5 --integral-gains 0.01 0.02 0.04 \\
        --turn-rate 0.05625 --course-lag 4.44
    .venv/bin/python examples/altitude_loop_check.py --gains 1 5       # UavPlant, its defaults
"""

from __future__ import annotations

import os
import sys

from uav_track.arguments import OneLineParser, assignment, number
from uav_track.identify import altitude_loop as loop
from uav_track.identify.experiments import IdentificationError, Plant
from uav_track.parameter_sets import ParameterSetError, read_parameter_set
from uav_track.paths import ROOT


def main(argv=None) -> int:
    parser = OneLineParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--fmu", default=os.path.join(ROOT, "target", "fmu", "UavPlant.fmu"))
    parser.add_argument("--params", help="parameter set whose plant section starts the plant")
    parser.add_argument("--plant", type=assignment, action="append", default=[], metavar="NAME=VALUE",
                        help="a plant parameter (a number), e.g. environment.windEast=5; repeatable")
    parser.add_argument("--gains", type=number("positive"), nargs="*", default=[1.0, 2.0, 5.0],
                        help="proportional gains k (C12) to check (default 1 2 5)")
    parser.add_argument("--integral-gains", type=number("positive"), nargs="*", default=[],
                        help="integral gains k_I (C13), 1/s, to check, also in the turn")
    parser.add_argument("--turn-rate", type=number("positive"), default=None,
                        help="rad/s of the steady turn (default: the orbit of --params, else none flown)")
    parser.add_argument("--course-lag", type=number("nonnegative"), default=0.0,
                        help="s the turn's course command is led by (the course channel's lag)")
    parser.add_argument("--drift-duration", type=number("positive"), default=loop.DRIFT_DURATION)
    parser.add_argument("--step", type=number("positive"), default=0.02, help="communication step, s")
    args = parser.parse_args(argv)
    if not os.path.isfile(args.fmu):
        parser.error(f"--fmu {args.fmu}: no such file")
    try:
        base = read_parameter_set(args.params) if args.params else None
        start = dict(base.plant) if base else {}
        if args.turn_rate is None and base and "trajectory.radius" in base.controller:
            args.turn_rate = float(base.controller["trajectory.groundSpeed"]) / float(base.controller["trajectory.radius"])
        for name, text in args.plant:
            start[name] = float(text)
    except (ParameterSetError, ValueError) as error:
        parser.error(str(error))
    try:
        plant = Plant(args.fmu, {}, start, args.step)
        try:
            open_loop = loop.check(plant, 0.0)
            print(f"{loop.CHECK_STEP:g} m step, loop open: {open_loop}")
            for k, k_i in [(k, 0.0) for k in args.gains] + [(0.0, k_i) for k_i in args.integral_gains]:
                closed = loop.check(plant, k, k_i)
                print(f"closed, {closed}: {'accepted' if closed.passes(open_loop) else 'refused'}")
            if args.turn_rate is not None:
                for k_i in [0.0] + list(args.integral_gains):
                    worst, ptp = loop.wander(plant, args.turn_rate, args.course_lag, args.drift_duration, k_i)
                    print(f"turn at {args.turn_rate:.4g} rad/s, {'loop open' if k_i == 0 else f'k_I = {k_i:g} 1/s'}: "
                          f"altitude up to {worst:.3g} m off the trim, {ptp:.3g} m peak to peak")
        finally:
            plant.close()
    except IdentificationError as error:
        print(f"{parser.prog}: {error}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
