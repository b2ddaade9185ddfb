"""The master library uav_track.master: connect_by_name's recording and ordering, its name map
for other plants, and the closed loop of the two FMUs it produces."""

from __future__ import annotations

import math
import os
import re
import zipfile
from pathlib import Path

import numpy as np
import pytest

from uav_track.master import CoSimulationError, connect_by_name
from support import PAPER_WIND  # scenarios/paper.json

AXES = ("north", "east", "down")
MEASURED = [f"{g}.{a}" for g in ("position", "velocity", "wind") for a in AXES]
COMMANDS = ["command.airspeed", "command.course", "command.altitude"]


@pytest.fixture(scope="module")
def paper_run(plant_fmu, controller_fmu):
    """The paper's scenario: 3 m/s wind from the west, 300 s at h = 0.2 s."""
    return connect_by_name(plant_fmu, controller_fmu, step=0.2, duration=300.0,
                           plant_start=PAPER_WIND)


pytestmark = pytest.mark.slow  # the 300 s paper scenario (about a second)


def test_one_row_per_communication_point(paper_run):
    r = paper_run
    assert len(r) == 1501
    assert r.time[0] == 0.0 and r.time[-1] == pytest.approx(300.0)
    assert np.allclose(np.diff(r.time), 0.2)
    for signals in (r.plant, r.controller):
        for name, values in signals.items():
            assert values.shape == (1501,), name
    # Every input and output of both FMUs is recorded, parameters are not.
    assert {"position.north", "command.course", "airspeed", "roll"} <= set(r.plant)
    assert {"error.tracking", "model.roll", "saturated", "position.north"} <= set(r.controller)
    assert "environment.windEast" not in r.plant and "k1" not in r.controller
    assert r.controller["saturated"].dtype == bool


def test_connections_and_signal_consistency(paper_run):
    r = paper_run
    assert sorted((c.source, c.target) for c in r.connections) == sorted(
        [(n, n) for n in MEASURED] + [(n, n) for n in COMMANDS])
    assert r.unconnected == []
    # In every row the controller saw the plant outputs of the same time ...
    for name in MEASURED:
        assert np.array_equal(r.controller[name], r.plant[name]), name
    # ... and the plant flew the commands recorded in the same row.
    for name in COMMANDS:
        assert np.array_equal(r.plant[name], r.controller[name]), name
    # Row 0 is the initial state: the plant where initial.* puts it, and the controller's design
    # model started from that measurement.
    assert (r.plant["position.north"][0], r.plant["position.east"][0], r.plant["altitude"][0]) == (-60.0, -40.0, 100.0)
    assert r.controller["error.observer"][0] == pytest.approx(0.0, abs=1e-9)
    assert [m for m in r.plant_log + r.controller_log if m.status >= 2] == []


def test_the_closed_loop_tracks_the_orbit(paper_run, figures):
    r = paper_run
    for signals in (r.plant, r.controller):
        for name, values in signals.items():
            if values.dtype != bool:
                assert np.all(np.isfinite(values)), name
    error = r.controller["error.tracking"]
    late = r.time >= 120.0
    figures("error.tracking at 0 s (m)", error[0])
    figures("max error.tracking after 120 s (m)", error[late].max())
    figures("mean error.tracking after 120 s (m)", error[late].mean())
    assert error[late].max() < 10.0
    assert np.all(np.abs(r.plant["roll"]) <= math.radians(45.0) + 1e-6)
    assert np.all((r.controller["command.airspeed"] >= 10.0) & (r.controller["command.airspeed"] <= 25.0))


def test_the_run_is_deterministic(plant_fmu, controller_fmu, paper_run):
    again = connect_by_name(plant_fmu, controller_fmu, step=0.2, duration=60.0,
                            plant_start=PAPER_WIND)
    n = len(again)
    for name, values in again.plant.items():
        assert np.array_equal(values, paper_run.plant[name][:n]), name
    for name, values in again.controller.items():
        if name.startswith("trajectory.feasibilityMargin"):
            continue  # checked over [startTime, stopTime]: depends on the run's length
        assert np.array_equal(values, paper_run.controller[name][:n]), name


RENAMES = {
    **{f"position.{a}": f"p_{a[0]}" for a in AXES},
    **{f"velocity.{a}": f"v_{a[0]}" for a in AXES},
    **{f"wind.{a}": f"w_{a[0]}" for a in AXES},
    "command.airspeed": "Va_c", "command.course": "chi_c", "command.altitude": "h_c",
}


def renamed_plant(plant_fmu: str, folder: Path, renames: dict[str, str]) -> str:
    """A copy of UavPlant.fmu whose model description names some variables differently: a
    stand-in for another plant (the binary addresses variables by value reference only)."""
    target = folder / "OtherPlant.fmu"
    with zipfile.ZipFile(plant_fmu) as source, zipfile.ZipFile(target, "w", zipfile.ZIP_DEFLATED) as out:
        for item in source.infolist():
            data = source.read(item.filename)
            if item.filename == "modelDescription.xml":
                text = data.decode()
                for old, new in renames.items():
                    text, n = re.subn(rf'name="{re.escape(old)}"', f'name="{new}"', text)
                    assert n == 1, old
                data = text.encode()
            out.writestr(item, data)
    return str(target)


def test_a_plant_with_other_names_is_connected_through_the_name_map(plant_fmu, controller_fmu, tmp_path, paper_run):
    other = renamed_plant(plant_fmu, tmp_path, RENAMES)
    r = connect_by_name(other, controller_fmu, step=0.2, duration=60.0,
                        plant_start=PAPER_WIND, name_map=RENAMES)
    assert r.unconnected == []
    assert sorted((c.source, c.target) for c in r.connections) == sorted(
        [(RENAMES[n], n) for n in MEASURED] + [(n, RENAMES[n]) for n in COMMANDS])
    n = len(r)
    for ours, theirs in RENAMES.items():
        assert np.array_equal(r.plant[theirs], paper_run.plant[ours][:n]), theirs
    assert np.array_equal(r.controller["error.tracking"], paper_run.controller["error.tracking"][:n])


def test_unmatched_controller_inputs_are_reported_and_keep_their_start(plant_fmu, controller_fmu, tmp_path):
    renames = {f"wind.{a}": f"w_{a[0]}" for a in AXES}
    other = renamed_plant(plant_fmu, tmp_path, renames)
    r = connect_by_name(other, controller_fmu, step=0.2, duration=2.0,
                        plant_start=PAPER_WIND)
    assert r.unconnected == [f"wind.{a}" for a in AXES]
    assert np.all(r.controller["wind.east"] == 0.0)
    assert np.all(r.plant["w_e"][5:] > 0.0)  # the plant does have an estimate, unconnected


def test_bad_name_maps_and_unconnectable_plants_are_errors(plant_fmu, controller_fmu, tmp_path):
    with pytest.raises(KeyError, match="noSuchVariable"):
        connect_by_name(plant_fmu, controller_fmu, duration=1.0, name_map={"position.north": "noSuchVariable"})
    other = renamed_plant(plant_fmu, tmp_path, {n: RENAMES[n] for n in COMMANDS})
    with pytest.raises(ValueError, match="command"):
        connect_by_name(other, controller_fmu, duration=1.0)


def test_an_fmu_error_is_raised_with_its_message(plant_fmu, controller_fmu):
    with pytest.raises(CoSimulationError, match=r"initial\.airspeed") as failure:
        connect_by_name(plant_fmu, controller_fmu, duration=1.0, plant_start={"initial.airspeed": 2.0})
    assert failure.value.time == 0.0
    assert any("initial.airspeed" in m.message for m in failure.value.plant_log)


def test_reused_instances_fly_the_same_loop_after_reset(plant_fmu, controller_fmu, paper_run, tmp_path):
    """A campaign worker keeps two Slaves (from folders extracted once) and flies many loops:
    after fmi2Reset every run equals a fresh one, also after a run with other parameters and
    after a run the plant refused; the folder survives the Slaves."""
    from fmpy import extract

    from uav_track.master import Slave

    folders = [extract(plant_fmu, unzipdir=str(tmp_path / "p")), extract(controller_fmu, unzipdir=str(tmp_path / "c"))]
    plant, controller = Slave(folders[0], "plant"), Slave(folders[1], "controller")
    try:
        wanted = ["position.north", "position.east", "position.down"]

        def fly(**start):
            return connect_by_name(plant, controller, step=0.2, duration=60.0, plant_signals=wanted,
                                   controller_signals=["command.course"], plant_start=start)

        first = fly(**PAPER_WIND)
        assert set(first.plant) == set(wanted) and set(first.controller) == {"command.course"}
        other = fly(**{"environment.windNorth": -5.0})
        assert not np.array_equal(other.plant["position.north"], first.plant["position.north"])
        with pytest.raises(CoSimulationError, match=r"initial\.airspeed"):
            fly(**{"initial.airspeed": 2.0})
        again = fly(**PAPER_WIND)
        n = len(again)
        for name in wanted:
            assert np.array_equal(first.plant[name], paper_run.plant[name][:n]), name
            assert np.array_equal(again.plant[name], first.plant[name]), name
        assert np.array_equal(again.controller["command.course"], paper_run.controller["command.course"][:n])
        assert not any("initial.airspeed" in m.message for m in again.plant_log)  # log of this run only
    finally:
        plant.close()
        controller.close()
    assert all(os.path.isdir(f) for f in folders)
