"""TrackingController.fmu with a plant that is not ours: PointMassPlant (PythonFMU, other variable
names, first-order-lag "autopilot"), connected by an explicit name map through
uav_track.master's connect_by_name; and fmpy's container FMU of our two FMUs."""

from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]
from uav_track.master import inclined_orbit

PLANT_FMU = ROOT / "target" / "fmu" / "UavPlant.fmu"
CONTROLLER_FMU = ROOT / "target" / "fmu" / "TrackingController.fmu"

#: controller-side name -> PointMassPlant name.
NAME_MAP = {
    "position.north": "pos_n", "position.east": "pos_e", "position.down": "pos_d",
    "velocity.north": "vel_n", "velocity.east": "vel_e", "velocity.down": "vel_d",
    "wind.north": "wind_n", "wind.east": "wind_e", "wind.down": "wind_d",
    "command.airspeed": "cmd_airspeed", "command.course": "cmd_course", "command.altitude": "cmd_alt",
}


@pytest.fixture(scope="module")
def other_plants(tmp_path_factory):
    pytest.importorskip("pythonfmu")
    from .build_plants import build

    return build(tmp_path_factory.mktemp("other_plant"))


def fly(plant_fmu, name_map, controller_start=None):
    from uav_track.master import connect_by_name

    r = connect_by_name(str(plant_fmu), str(CONTROLLER_FMU), step=0.2, duration=300.0,
                        plant_start={"wind_east": 3.0},  # 3 m/s east wind; start (-60, -40) m,
                        controller_start=controller_start, name_map=name_map)  # 100 m, north, 15 m/s
    t = r.time
    eta = np.stack([r.plant["pos_n"], r.plant["pos_e"], r.plant["pos_d"]], axis=1)
    err = np.linalg.norm(eta - inclined_orbit(t), axis=1)
    return r, t, err


@pytest.mark.parametrize("velocity", [True, False], ids=["with-velocity", "useVelocityInput-false"])
def test_point_mass_plant_converges(other_plants, velocity):
    if velocity:
        fmu, name_map, start = other_plants["point_mass_plant"], NAME_MAP, None
    else:
        fmu = other_plants["point_mass_plant_no_velocity"]
        name_map = {k: v for k, v in NAME_MAP.items() if not k.startswith("velocity.")}
        start = {"useVelocityInput": False}
    r, t, err = fly(fmu, name_map, start)
    assert r.plant["pos_n"][0] == -60.0 and r.plant["pos_e"][0] == -40.0 and r.plant["alt"][0] == 100.0
    window = (t >= 170.0) & (t <= 300.0)
    print(f"{fmu.name}: max |eta - eta_d| over 170..300 s = {err[window].max():.2f} m, at 300 s {err[-1]:.2f} m")
    assert err[window].max() < 10.0
    # The controller's own reference is eq. (16) once the start blend (60 s) is over.
    ref = np.stack([r.controller[f"reference.{a}"] for a in ("north", "east", "down")], axis=1)
    assert np.abs(ref - inclined_orbit(t))[t >= 60.0].max() < 1e-6
    assert np.allclose(r.controller["error.tracking"], err, atol=1e-6)
    assert (r.unconnected == []) == velocity


def test_container_fmu_matches_gauss_seidel(tmp_path):
    """fmpy's container FMU of UavPlant + TrackingController, simulated by fmpy.simulate_fmu, flies
    the same orbit as uav_track.master's Gauss-Seidel master. Tolerance 3 m: the container
    exchanges values in its own order (a command reaches the plant one communication step later
    than in the controller-first Gauss-Seidel master), and one step of delay at 15 m/s and
    h = 0.2 s is at most 3 m along the track (observed: about 1.8 m)."""
    from .container import create
    from uav_track.master import connect_by_name
    from fmpy import simulate_fmu

    container = create(PLANT_FMU, CONTROLLER_FMU, tmp_path / "Container.fmu", step=0.2, wind_east=3.0)
    c = simulate_fmu(str(container), stop_time=300.0, output_interval=0.2,
                     output=["north", "east", "down", "trackingError"])
    g = connect_by_name(str(PLANT_FMU), str(CONTROLLER_FMU), step=0.2, duration=300.0,
                        plant_start={"environment.windEast": 3.0})
    assert np.allclose(c["time"], g.time)
    pc = np.stack([c["north"], c["east"], c["down"]], axis=1)
    pg = np.stack([g.plant[f"position.{a}"] for a in ("north", "east", "down")], axis=1)
    gap = np.linalg.norm(pc - pg, axis=1)
    print(f"container vs Gauss-Seidel: max position difference {gap.max():.2f} m")
    assert gap.max() < 3.0
    window = g.time >= 170.0
    for err in (c["trackingError"], np.linalg.norm(pc - inclined_orbit(g.time), axis=1)):
        assert err[window].max() < 10.0
