#!/usr/bin/env python3
"""The identify command's check of an altitude outer loop ((C12), uav_track.identify.altitude_loop)
for chosen gains on any plant FMU: a step of the altitude reference flown with the loop open
(k = 0) and closed at each --gains k, h_c = r + k (r - h) recomputed every 0.2 s. Prints the
overshoot and how much the altitude still moves over the second half, and whether the
identify command would accept the gain.

    .venv/bin/python examples/altitude_loop_check.py --fmu target/fmu/JsbsimPlant.fmu \\
        --params examples/jsbsim_c172x.json --gains 1 2 5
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
    parser.add_argument("--gains", type=number("positive"), nargs="+", default=[1.0, 2.0, 5.0])
    parser.add_argument("--step", type=number("positive"), default=0.02, help="communication step, s")
    args = parser.parse_args(argv)
    if not os.path.isfile(args.fmu):
        parser.error(f"--fmu {args.fmu}: no such file")
    try:
        start = dict(read_parameter_set(args.params).plant) if args.params else {}
        for name, text in args.plant:
            start[name] = float(text)
    except (ParameterSetError, ValueError) as error:
        parser.error(str(error))
    try:
        plant = Plant(args.fmu, {}, start, args.step)
        try:
            open_loop = loop.check(plant, 0.0)
            print(f"{loop.CHECK_STEP:g} m step, loop open: {open_loop}")
            for k in args.gains:
                closed = loop.check(plant, k)
                print(f"closed: {closed}: {'accepted' if closed.passes(open_loop) else 'refused'}")
        finally:
            plant.close()
    except IdentificationError as error:
        print(f"{parser.prog}: {error}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
