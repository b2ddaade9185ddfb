"""Fresh runs of the packaged FMUs against their committed reference results (reference.py)."""

from __future__ import annotations

import numpy as np
import pytest

import reference

# Same binary, same inputs: the runs are deterministic, so only libm differences between
# machines need room.
RTOL, ATOL = 1e-9, 1e-9


@pytest.fixture(scope="module")
def fresh(plant_fmu, controller_fmu, plant_6dof_fmu):
    return reference.runs(plant_fmu, controller_fmu, plant_6dof_fmu)


@pytest.mark.parametrize("name", ["UavPlant", "TrackingController", "UavPlant6Dof"])
def test_run_matches_the_reference_result(fresh, name):
    expected = reference.read(reference.REFERENCE / f"{name}_ref.csv")
    actual = fresh[name]
    assert list(actual) == list(expected), "the recorded signals changed"
    for signal, values in expected.items():
        assert len(actual[signal]) == len(values), signal
        worst = np.max(np.abs(actual[signal] - values) / (ATOL + RTOL * np.abs(values)))
        assert worst <= 1.0, (
            f"{name}.{signal} departs from tests/reference/{name}_ref.csv (x{worst:.3g} the tolerance); "
            "after an intended change run `.venv/bin/python tests/python/reference.py --write`"
        )


def test_the_plant_reference_shows_the_manoeuvre():
    # The reference itself is a plausible flight: the steps were flown.
    ref = reference.read(reference.REFERENCE / "UavPlant_ref.csv")
    end = ref["time"] >= 55.0
    assert np.allclose(ref["airspeed"][end], 17.0, atol=0.5)
    assert np.allclose(ref["course"][end], 1.2, atol=np.radians(3.0))
    assert np.allclose(ref["altitude"][end], 115.0, atol=2.0)


def test_the_6dof_reference_shows_the_manoeuvre_from_the_trim():
    ref = reference.read(reference.REFERENCE / "UavPlant6Dof_ref.csv")
    before = ref["time"] < 5.0
    # Trimmed at 25 m/s (docs/plants.md's trim: alpha 2.85 deg, residual ~1e-15); until the first
    # step it only turns out of the 3 m/s crosswind's 0.12 rad of drift onto course 0.
    assert np.allclose(ref["altitude"][before], 100.0, atol=0.5)
    assert np.allclose(ref["airspeed"][before], 25.0, atol=0.2)
    assert np.all(ref["trim.residual"] < 1e-9)
    assert np.degrees(ref["trim.alpha"][0]) == pytest.approx(2.85, abs=0.01)
    end = ref["time"] >= 55.0
    assert np.allclose(ref["airspeed"][end], 28.0, atol=0.5)
    assert np.allclose(ref["course"][end], 1.2, atol=np.radians(3.0))
    assert np.allclose(ref["altitude"][end], 115.0, atol=2.0)
    # The course step is flown at the bank limit, the attitude is in the record.
    assert np.degrees(np.max(np.abs(ref["roll"]))) == pytest.approx(45.0, abs=1.0)
