"""Flights that fail on purpose in the middle of the run, in one process, run by
test_failing_flight.py as a script: ``python failing_flight.py PLANT_FMU CONTROLLER_FMU OUT_DIR``.

Each flight is made to fail after 30 s of flight -- an exception in the master (a failed
assertion), an FMU error (a NaN measurement refused by the controller's fmi2SetReal), a plant that
flies into NaN (a PythonFMU plant, whose library runs Python inside this interpreter) -- and the
script checks that the failure arrives as an ordinary exception, that every FMU was freed and
its extraction folder removed, and that full garbage collections afterwards are harmless. It
prints one line per flight and ``finished normally``; a crash shows as a signal exit code.
"""

from __future__ import annotations

import gc
import math
import os
import sys
from pathlib import Path

from uav_track import master as cosim
from uav_track.master import CoSimulationError, Slave, connect_by_name

HERE = Path(__file__).resolve().parent

FAIL_AT = 30.0


class Planted(AssertionError):
    """The failure the master's progress callback raises on purpose."""


def check_freed(slaves: list[Slave]) -> None:
    for s in slaves:
        assert s._closed, f"{s} was not freed"
        assert not os.path.exists(s._unzipdir), f"{s._unzipdir} was not removed"
    assert not cosim._sinks, f"log sinks left behind: {list(cosim._sinks)}"
    for _ in range(3):
        gc.collect()


def assertion_mid_run(plant_fmu: str, controller_fmu: str, name_map=None, start=None) -> str:
    made = []
    original = cosim.Slave.__init__

    def recording_init(self, *args, **kwargs):
        original(self, *args, **kwargs)
        made.append(self)

    def progress(t: float) -> None:
        if t >= FAIL_AT:
            raise Planted(f"planted failure at t = {t:.1f} s")

    cosim.Slave.__init__ = recording_init
    try:
        connect_by_name(plant_fmu, controller_fmu, step=0.2, duration=300.0, progress=progress,
                        name_map=name_map, controller_start=start)
    except Planted as e:
        message = str(e)
    else:
        raise SystemExit("the planted assertion did not propagate")
    finally:
        cosim.Slave.__init__ = original
    assert len(made) == 2, made
    check_freed(made)
    return message


def fmu_error_mid_run(plant_fmu: str, controller_fmu: str) -> str:
    plant, controller = Slave(plant_fmu, "plant"), Slave(controller_fmu, "controller")
    try:
        def progress(t: float) -> None:
            if t >= FAIL_AT:
                controller.set("position.north", math.nan)  # refused: fmi2Error

        try:
            connect_by_name(plant, controller, step=0.2, duration=300.0, progress=progress,
                            plant_start={"environment.windEast": 3.0})
        except CoSimulationError as e:
            message = str(e)
        else:
            raise SystemExit("the refused NaN did not fail the flight")
        assert "position.north" in message and "NaN" in message.replace("nan", "NaN"), message
    finally:
        plant.free()
        controller.free()
    check_freed([plant, controller])
    return message.splitlines()[0][:160]


def nan_plant_mid_run(plant_fmu: str, controller_fmu: str, name_map) -> str:
    plant, controller = Slave(plant_fmu, "plant"), Slave(controller_fmu, "controller")
    try:
        def progress(t: float) -> None:
            if t >= FAIL_AT:
                plant.set("tau_airspeed", math.nan)  # the plant's airspeed becomes NaN

        try:
            connect_by_name(plant, controller, step=0.2, duration=300.0, progress=progress,
                            name_map=name_map, controller_start={"useVelocityInput": False})
        except CoSimulationError as e:
            message, failed_at = str(e), e.time
        else:
            raise SystemExit("the NaN plant did not fail the flight")
        assert failed_at >= FAIL_AT and "fmi2SetReal" in message, message
    finally:
        plant.free()
        controller.free()
    check_freed([plant, controller])
    return message.splitlines()[0][:160]


def main() -> int:
    plant_fmu, controller_fmu, out = sys.argv[1:4]
    from other_plant.build_plants import build
    from other_plant.test_other_plant import NAME_MAP

    other = build(Path(out))["point_mass_plant_no_velocity"]
    no_velocity = {k: v for k, v in NAME_MAP.items() if not k.startswith("velocity.")}
    print("assertion, UavPlant:", assertion_mid_run(plant_fmu, controller_fmu), flush=True)
    print("assertion, PythonFMU plant:", assertion_mid_run(str(other), controller_fmu, no_velocity,
                                                            {"useVelocityInput": False}), flush=True)
    print("FMU error:", fmu_error_mid_run(plant_fmu, controller_fmu), flush=True)
    print("NaN plant:", nan_plant_mid_run(str(other), controller_fmu, no_velocity), flush=True)
    # A second flight of the same PythonFMU model in this process must still work.
    r = connect_by_name(str(other), controller_fmu, step=0.2, duration=20.0, name_map=no_velocity,
                        controller_start={"useVelocityInput": False})
    assert len(r.time) == 101 and all(math.isfinite(x) for x in r.plant["pos_n"]), r.plant["pos_n"]
    # Instantiations never take references from the slave module's globals (PythonFMU 0.7.0
    # alone takes one per instantiation; this module has few enough that they run out).
    module = sys.modules["point_mass_plant_no_velocity"]
    gc.collect()
    before = sys.getrefcount(vars(module))
    for _ in range(3):
        with Slave(str(other)) as s:
            s.initialize({})
            s.step(0.2)
    check_freed([])
    after = sys.getrefcount(vars(module))
    assert after >= before, f"module globals lost {before - after} references"
    print(f"module globals: {before} references before 3 instantiations, {after} after", flush=True)
    print("finished normally", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
