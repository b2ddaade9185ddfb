"""The console script ``uav-track``: one command per job, each with its own options.

    uav-track fly [OPTIONS]                 the main job: the paper's scenario (uav_track.fly)
    uav-track identify [OPTIONS]            a plant's autopilot as controller parameters
    uav-track identify-check [OPTIONS]      the scenario flown with an identified parameter set
    uav-track campaign run|check|report     robustness campaigns on Dask

``uav-track COMMAND --help`` lists a command's options.
"""

from __future__ import annotations

import importlib
import sys

from uav_track.arguments import OneLineParser

#: command -> (module whose main(argv) runs it, one line of help)
COMMANDS = {
    "fly": ("uav_track.fly", "fly the paper's scenario with the packaged FMUs (the main job)"),
    "identify": ("uav_track.identify.autopilot", "identify a plant FMU's autopilot as TrackingController parameters"),
    "identify-check": ("uav_track.identify.check", "fly the paper's scenario with an identified parameter set"),
    "campaign": ("uav_track.campaign.runner", "robustness campaigns on Dask: run, check, report"),
}


def _parser() -> OneLineParser:
    parser = OneLineParser(prog="uav-track", description="The Python tooling of the UAV trajectory-tracking FMUs.",
                          epilog="uav-track COMMAND --help lists the options of a command.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name, (_, help) in COMMANDS.items():
        sub.add_parser(name, help=help, add_help=False)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv or argv[0] not in COMMANDS:
        _parser().parse_args(argv[:1])  # --help, or one line for a missing or unknown command
        return 2
    module = importlib.import_module(COMMANDS[argv[0]][0])
    return module.main(argv[1:], prog=f"uav-track {argv[0]}") or 0
