"""Fresh runs of the packaged FMUs against their committed reference results (reference.py)."""

from __future__ import annotations

import numpy as np
import pytest

import reference

# Same binary, same inputs: the runs are deterministic, so only libm differences between
# machines need room.
RTOL, ATOL = 1e-9, 1e-9


@pytest.fixture(scope="module")
def fresh(plant_fmu, controller_fmu):
    return reference.runs(plant_fmu, controller_fmu)


@pytest.mark.parametrize("name", ["UavPlant", "TrackingController"])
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
