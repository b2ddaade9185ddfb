"""The identify command on SaturatingPlant (saturating_plant.py, a stand-in for JSBSim's c172x
under c172ap, issue 17): a bank-limited second-order heading hold, a slow throttle, a
rate-limited climb, and a start transient the hold commands do not see. The command must wait
until the plant has settled (and refuse one that never does, in one line), find the bank limit,
drop a turn beyond it, fit the second-order course loop, and write a set the controller accepts.

Built and identified in processes of their own, as test_identify_other_plant.py explains."""

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]

BUILD = """
import sys
from pathlib import Path
from pythonfmu import FmuBuilder
print(FmuBuilder.build_FMU(Path(sys.argv[1]) / "saturating_plant.py", dest=sys.argv[2]))
"""


@pytest.fixture(scope="module")
def saturating_plant(tmp_path_factory):
    pytest.importorskip("pythonfmu")
    out = tmp_path_factory.mktemp("saturating_plant")
    built = subprocess.run([sys.executable, "-c", BUILD, str(HERE), str(out)], capture_output=True, text=True, timeout=300)
    assert built.returncode == 0, built.stderr
    return str(out / "SaturatingPlant.fmu")


def identify(fmu, tmp_path, *args):
    out = tmp_path / "identified.json"
    done = subprocess.run([sys.executable, "-m", "uav_track", "identify", "--fmu", fmu,
                           "--out", str(out), "--plot", str(tmp_path / "identified.png"), *args],
                          capture_output=True, text=True, timeout=600)
    return done, out


def test_waits_for_a_slow_plant_finds_the_bank_limit_and_drops_a_turn_beyond_it(saturating_plant, tmp_path, controller_fmu):
    # A decaying 8 m / 1 m/s start transient (15 s): within the settle tolerance after ~45 s.
    done, out = identify(saturating_plant, tmp_path, "--plant", "wobble_altitude=8", "--plant", "wobble_airspeed=1",
                         "--plant", "environment.windEast=3", "--turn-rates", "0.1,0.25", "--step", "0.05")
    assert done.returncode == 0, done.stderr
    print(done.stdout)
    settled = float(re.search(r"settled on the hold commands after ([\d.]+) s", done.stdout).group(1))
    assert 30.0 <= settled <= 80.0  # a fixed 10 s trim would have started inside the transient
    # g tan(30 deg)/30 m/s = 0.189 rad/s: the 0.25 rad/s turn cannot be flown and is left out.
    assert re.search(r"left out: turn at 0\.25 rad/s: the course turned at", done.stdout)
    assert "left out: turn at 0.1 rad/s" not in done.stdout
    course = re.search(r"course .*limit ([\d.]+) deg/s; bank up to ([\d.]+) deg", done.stdout)
    assert math.radians(float(course.group(1))) == pytest.approx(9.80665 * math.tan(math.radians(30.0)) / 30.0, rel=0.05)
    assert float(course.group(2)) == pytest.approx(30.0, abs=0.5)
    # The second-order fit recovers the loop: T = 6 s at 30 m/s behind a 2 s bank lag.
    second = re.search(r"T = ([\d.]+) s, bank lag ([\d.]+) s", done.stdout)
    assert float(second.group(1)) == pytest.approx(6.0, rel=0.1)
    assert float(second.group(2)) == pytest.approx(2.0, rel=0.2)
    p = json.loads(out.read_text())["controller"]
    assert p["autopilot.headingRateForm"] is True
    assert p["autopilot.courseTimeConstant"] == pytest.approx(6.0, rel=0.05)
    assert p["autopilot.airspeedTimeConstant"] == pytest.approx(25.0, rel=0.1)
    # The design model may bank to 80 % of the aircraft's turn rate and climb at 80 % of its 3 m/s.
    assert p["envelope.maxRoll"] == pytest.approx(math.atan(0.8 * math.tan(math.radians(30.0))), abs=0.01)
    assert p["envelope.maxFlightPathAngle"] == pytest.approx(math.asin(0.8 * 3.0 / 30.0), abs=0.005)
    from uav_track.master import Slave

    with Slave(controller_fmu) as c:
        c.initialize(p)  # every value is inside the declared ranges and the orbit stays feasible
        assert c.errors() == []


def test_a_plant_that_never_settles_is_refused_in_one_line(saturating_plant, tmp_path):
    done, out = identify(saturating_plant, tmp_path, "--plant", "wobble_altitude=5", "--plant", "wobble_decay=0",
                         "--step", "0.1")
    assert done.returncode == 1
    assert len(done.stderr.strip().splitlines()) == 1 or all(
        line.startswith("flying:") for line in done.stderr.strip().splitlines()[:-1]), done.stderr
    last = done.stderr.strip().splitlines()[-1]
    assert "the plant does not settle: its altitude still moves by" in last and "after 300 s" in last, last
    assert "Traceback" not in done.stderr
    assert not out.exists()
