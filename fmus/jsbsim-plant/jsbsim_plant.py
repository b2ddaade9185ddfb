"""JsbsimPlant: a JSBSim aircraft flown by its own JSBSim autopilot, as an FMI 2.0 Co-Simulation
plant with UavPlant's interface names (docs/interface.md, /work/shared/INTERFACE.md).

The aircraft (``jsbsim.aircraft``, default c172x) and its autopilot file (``jsbsim.autopilot``,
default the one the aircraft file names, e.g. c172ap.xml) come from the pinned ``jsbsim`` Python
package. At fmi2ExitInitializationMode the aircraft is put at the initial point and trimmed by
JSBSim's own full trim; where JSBSim cannot trim it, the call fails with a message naming the
condition. Then the autopilot's heading and altitude holds are engaged and, every step, given
the commands:

* ``command.course`` -> ``ap/heading_setpoint`` (deg, 0..360): the course, less the wind-crab
  angle from the known wind and the measured airspeed when ``autopilot.windCorrection`` is true
  (what an FMS/GPS course mode in front of a heading hold does; see README.md here);
* ``command.altitude`` -> ``ap/altitude_setpoint`` (ft);
* ``command.airspeed`` -> an autothrottle of ours (none of the shipped light-aircraft autopilot
  files holds airspeed): PI on the true-airspeed error plus a climb-rate feed-forward, about the
  trim throttle, with anti-windup (README.md here).

Units: SI and rad at the FMU boundary; JSBSim works in ft, ft/s, deg, and the conversions are
all in this file (``FT``).
"""

from __future__ import annotations

import ctypes
import io
import math
import os
import re
import shutil
import sys
import tempfile

from pythonfmu import Boolean, Fmi2Causality, Fmi2Slave, Fmi2Variability, Real, String
from pythonfmu.enums import Fmi2Status

FT = 0.3048  # m per ft (exact)
GRAVITY = 9.80665  # m/s^2
# WGS84, as JSBSim's geodetic position: the local north/east scale at the origin (lat = lon = 0).
WGS84_A = 6378137.0
WGS84_E2 = 6.69437999014e-3
MERIDIAN_RADIUS = WGS84_A * (1.0 - WGS84_E2)  # M at latitude 0
NORMAL_RADIUS = WGS84_A  # N at latitude 0


def wrap(angle: float) -> float:
    """Angle in (-pi, pi]."""
    return math.atan2(math.sin(angle), math.cos(angle))


class PlantError(RuntimeError):
    """A configuration the plant refuses; the message names the condition."""


# The JSBSim autopilot properties the plant drives (c172ap.xml, c310ap.xml, global5000ap.xml).
AUTOPILOT_PROPERTIES = ("ap/heading_setpoint", "ap/heading_hold", "ap/altitude_setpoint", "ap/altitude_hold")

# Parameters: name -> (start, description). Real unless the start is a str or bool.
PARAMETERS = {
    "environment.windNorth": (0.0, "Steady wind, north component (m/s; the velocity of the air, NED)"),
    "environment.windEast": (0.0, "Steady wind, east component (m/s)"),
    "environment.windDown": (0.0, "Steady wind, down component (m/s)"),
    "initial.north": (-300.0, "Initial position north of the local origin (m)"),
    "initial.east": (600.0, "Initial position east of the local origin (m)"),
    "initial.altitude": (1000.0, "Initial altitude above sea level = above the (flat, 0 m) terrain (m)"),
    "initial.airspeed": (45.0, "Initial true airspeed, trimmed by JSBSim (m/s)"),
    "initial.heading": (0.0, "Initial true heading (rad)"),
    "jsbsim.aircraft": ("c172x", "JSBSim aircraft name (a folder of jsbsim.root/aircraft)"),
    "jsbsim.autopilot": ("", "Autopilot system file put in place of the aircraft's <autopilot file=...>: a path to an XML file, "
                         "or the name of a file in the aircraft's folder (e.g. c172ap); empty = the aircraft's own"),
    "jsbsim.root": ("", "JSBSim root folder (aircraft/, engine/, systems/); empty = the jsbsim package's"),
    "jsbsim.rate": (120.0, "JSBSim integration rate (Hz)"),
    "autopilot.windCorrection": (True, "Give the heading hold the course less the wind-crab angle from the known wind "
                                 "(FMS course mode); false: the course itself as heading setpoint"),
    "autothrottle.kp": (0.05, "Autothrottle proportional gain (throttle per m/s of airspeed error)"),
    "autothrottle.ki": (0.005, "Autothrottle integral gain (throttle per m of integrated airspeed error)"),
    "autothrottle.altitudeGain": (0.01, "Autothrottle gain on the altitude error (throttle per m)"),
    "autothrottle.altitudeIntegralGain": (0.0, "Autothrottle integral gain on the altitude error (throttle per m s; "
                                          "0.001 with the defaults integrates the energy mix; docs/real-aircraft.md)"),
}

INPUTS = {
    "command.airspeed": (45.0, "Commanded true airspeed (m/s), to the autothrottle"),
    "command.course": (0.0, "Commanded course over ground (rad, any angle), to the heading hold"),
    "command.altitude": (1000.0, "Commanded altitude (m), to the altitude hold"),
}

OUTPUTS = {
    "position.north": "Position north of the local origin (m)",
    "position.east": "Position east of the local origin (m)",
    "position.down": "Position down = -altitude (m)",
    "velocity.north": "Ground velocity, north (m/s)",
    "velocity.east": "Ground velocity, east (m/s)",
    "velocity.down": "Ground velocity, down (m/s)",
    "wind.north": "The wind the plant knows (= environment.windNorth), north (m/s)",
    "wind.east": "The wind the plant knows, east (m/s)",
    "wind.down": "The wind the plant knows, down (m/s)",
    "airspeed": "True airspeed (m/s)",
    "course": "Course over ground atan2(v_east, v_north) (rad)",
    "heading": "True heading (rad)",
    "roll": "Roll angle (rad)",
    "flightPathAngle": "Flight-path angle over ground atan2(-v_down, ground speed) (rad)",
    "altitude": "Altitude above sea level (m)",
    "pitch": "Pitch angle (rad)",
    "throttle": "Throttle of the autothrottle, 0..1",
    "autopilot.headingSetpoint": "Heading setpoint given to the JSBSim heading hold (rad)",
}


class _CapturedStdout:
    """Captures what JSBSim prints (the trim's reasons), so the FMU can quote it in its message
    instead of writing to the master's terminal: both file descriptor 1 and ``sys.stdout``, as
    the jsbsim package may send C++'s std::cout to either."""

    def __enter__(self):
        self.text = ""
        self._file = tempfile.TemporaryFile(mode="w+b")
        _flush_c_stdout()
        self._saved = os.dup(1)
        os.dup2(self._file.fileno(), 1)
        self._stdout, sys.stdout = sys.stdout, io.StringIO()
        return self

    def __exit__(self, *exc):
        _flush_c_stdout()
        python_text, sys.stdout = sys.stdout.getvalue(), self._stdout
        os.dup2(self._saved, 1)
        os.close(self._saved)
        self._file.seek(0)
        self.text = self._file.read().decode("utf-8", "replace") + python_text
        self._file.close()


def _flush_c_stdout():
    try:
        ctypes.CDLL(None).fflush(None)
    except (OSError, AttributeError):
        pass


class Aircraft:
    """The JSBSim side, without FMI: load, trim, fly a communication step, read the outputs."""

    def __init__(self, p: dict):
        import jsbsim

        self.p = p
        self.wind = (p["environment.windNorth"], p["environment.windEast"], p["environment.windDown"])
        rate = p["jsbsim.rate"]
        if not (math.isfinite(rate) and 10.0 <= rate <= 2000.0):
            raise PlantError(f"jsbsim.rate = {rate:g} Hz is outside 10..2000 Hz")
        self.dt = 1.0 / rate
        for name in ("initial.north", "initial.east", "initial.altitude", "initial.airspeed", "initial.heading"):
            if not math.isfinite(p[name]):
                raise PlantError(f"{name} = {p[name]} is not finite")
        for name in ("autothrottle.kp", "autothrottle.ki", "autothrottle.altitudeGain",
                     "autothrottle.altitudeIntegralGain"):
            if not (math.isfinite(p[name]) and p[name] >= 0.0):
                raise PlantError(f"{name} = {p[name]} must be a finite gain >= 0")
        if not p["initial.altitude"] > 50.0:
            raise PlantError(f"initial.altitude = {p['initial.altitude']:g} m: the plant starts in flight, above 50 m")
        if not p["initial.airspeed"] > 0.0:
            raise PlantError(f"initial.airspeed = {p['initial.airspeed']:g} m/s must be > 0")
        root = p["jsbsim.root"] or jsbsim.get_default_root_dir()
        aircraft = p["jsbsim.aircraft"]
        if not re.fullmatch(r"[A-Za-z0-9_.+-]+", aircraft or "") or not os.path.isfile(
                os.path.join(root, "aircraft", aircraft, f"{aircraft}.xml")):
            raise PlantError(f"jsbsim.aircraft = {aircraft!r}: no aircraft/{aircraft}/{aircraft}.xml in {root}")
        self._tmp = None
        if p["jsbsim.autopilot"]:
            root = self._root_with_autopilot(root, aircraft, p["jsbsim.autopilot"])
        with _CapturedStdout() as out:
            self.fdm = jsbsim.FGFDMExec(root)
            self.fdm.set_debug_level(0)
            loaded = self.fdm.load_model(aircraft)
        if not loaded:
            raise PlantError(f"JSBSim cannot load jsbsim.aircraft = {aircraft!r}: {out.text.strip()[-300:]}")
        missing = [n for n in AUTOPILOT_PROPERTIES if not self._has(n)]
        if missing:
            raise PlantError(f"the autopilot of {aircraft!r} has no {', '.join(missing)} "
                             "(the plant needs a heading hold and an altitude hold by these names)")
        self.fdm.set_dt(self.dt)
        self.engines = self.fdm.get_propulsion().get_num_engines()
        self._trim()
        self.steps = 0
        self.start = None  # time of the first communication point
        # Autothrottle state: the trim throttle is the operating point the PI works about.
        self.throttle_trim = self.fdm["fcs/throttle-cmd-norm"]
        self.throttle = self.throttle_trim
        self.integral = 0.0
        self.height_integral = 0.0
        self.command = (p["initial.airspeed"], self.course(), p["initial.altitude"])
        self.heading_setpoint = self.heading()
        self.fdm["ap/altitude_setpoint"] = p["initial.altitude"] / FT
        self.fdm["ap/heading_setpoint"] = math.degrees(self.heading()) % 360.0
        self.fdm["ap/altitude_hold"] = 1
        self.fdm["ap/heading_hold"] = 1

    def _has(self, name):
        try:
            self.fdm[name]
            return True
        except KeyError:
            return False

    def _root_with_autopilot(self, root, aircraft, autopilot):
        """A JSBSim root in a temporary folder whose aircraft names `autopilot` as its autopilot:
        the aircraft folder copied, its <autopilot file="..."> pointed at the new file, engine/
        and systems/ linked (JSBSim reads the autopilot from the aircraft file only)."""
        folder = os.path.join(root, "aircraft", aircraft)
        source = autopilot if os.path.isabs(autopilot) else os.path.join(folder, autopilot)
        if not source.endswith(".xml"):
            source += ".xml"
        if not os.path.isfile(source):
            raise PlantError(f"jsbsim.autopilot = {autopilot!r}: no such file ({source})")
        with open(os.path.join(folder, f"{aircraft}.xml"), encoding="utf-8") as f:
            text = f.read()
        pattern = re.compile(r'(<autopilot\s+file\s*=\s*")([^"]*)(")')
        if not pattern.search(text):
            raise PlantError(f"jsbsim.autopilot: aircraft {aircraft!r} has no <autopilot file=...> element to replace")
        self._tmp = tempfile.mkdtemp(prefix="jsbsim-plant-")
        target = os.path.join(self._tmp, "aircraft", aircraft)
        shutil.copytree(folder, target)
        name = "jsbsim_plant_autopilot"
        shutil.copyfile(source, os.path.join(target, name + ".xml"))
        with open(os.path.join(target, f"{aircraft}.xml"), "w", encoding="utf-8") as f:
            f.write(pattern.sub(lambda m: m.group(1) + name + m.group(3), text, count=1))
        for sub in ("engine", "systems"):
            if os.path.isdir(os.path.join(root, sub)):
                os.symlink(os.path.join(root, sub), os.path.join(self._tmp, sub))
        return self._tmp

    def _trim(self):
        p, fdm = self.p, self.fdm
        wn, we, wd = self.wind
        north0, east0, h0 = p["initial.north"], p["initial.east"], p["initial.altitude"]
        fdm["ic/terrain-elevation-ft"] = 0.0
        fdm["ic/lat-geod-rad"] = north0 / (MERIDIAN_RADIUS + h0)
        fdm["ic/long-gc-rad"] = east0 / (NORMAL_RADIUS + h0)
        fdm["ic/h-sl-ft"] = h0 / FT
        psi = p["initial.heading"] % (2 * math.pi)
        airspeed = p["initial.airspeed"]
        fdm["ic/psi-true-rad"] = psi
        # The order matters: the ground velocity first (air velocity along the heading plus the
        # wind), then the wind, which JSBSim's IC applies keeping the ground velocity; so the
        # aircraft starts without sideslip at the initial airspeed. The trim re-initializes from
        # this IC, so the wind must be in it (atmosphere/wind-* set before would be lost).
        fdm["ic/vn-fps"] = (airspeed * math.cos(psi) + wn) / FT
        fdm["ic/ve-fps"] = (airspeed * math.sin(psi) + we) / FT
        fdm["ic/vd-fps"] = 0.0
        fdm["ic/vw-mag-fps"] = math.hypot(wn, we) / FT
        fdm["ic/vw-dir-deg"] = math.degrees(math.atan2(we, wn)) % 360.0  # where the wind blows to
        fdm.run_ic()
        fdm["propulsion/set-running"] = -1
        # The setpoints before the trim: the autopilot's filters run during the trim's
        # iterations, and with the default setpoints (0 ft, 0 deg) their lags would be charged
        # with a full-scale error (a -100 ft climb-rate demand) that kicks the aircraft when the
        # holds are engaged.
        fdm["ap/altitude_setpoint"] = h0 / FT
        fdm["ap/heading_setpoint"] = math.degrees(psi) % 360.0
        if self._has("gear/gear-cmd-norm"):  # in flight: a retractable gear up (the c310 does not trim with it down)
            fdm["gear/gear-cmd-norm"] = 0.0
            fdm["gear/gear-pos-norm"] = 0.0
        import jsbsim

        condition = (f"{p['jsbsim.aircraft']} at initial.airspeed = {p['initial.airspeed']:g} m/s, "
                     f"initial.altitude = {h0:g} m, wind ({wn:.2f}, {we:.2f}, {wd:.2f}) m/s")
        with _CapturedStdout() as out:
            try:
                fdm["simulation/do_simple_trim"] = 1  # JSBSim's full trim
                failed = None
            except jsbsim.TrimFailureError as error:
                failed = str(error)
        if failed is not None:
            axes = re.findall(r"(\w+) doesn't appear to be trimmable", out.text)
            meaning = {
                "udot": "thrust cannot balance drag (too fast for its engine, or too slow, behind the power curve)",
                "wdot": "lift cannot balance weight (too slow: beyond its maximum lift, or too fast for the elevator)",
                "qdot": "no elevator/pitch trim balances the pitching moment",
                "vdot": "no lateral balance", "pdot": "no roll balance", "rdot": "no yaw balance",
            }
            reasons = "; ".join(f"{a}: {meaning.get(a, 'not trimmable')}" for a in axes) or "the trim did not converge"
            raise PlantError(f"JSBSim does not trim {condition}: {reasons} (JSBSim: {failed})")
        # JSBSim's IC takes horizontal wind only; the vertical part is set after the trim (which
        # would reset it), and the altitude hold takes it out.
        fdm["atmosphere/wind-down-fps"] = wd / FT
        airspeed = fdm["velocities/vt-fps"] * FT
        if abs(airspeed - p["initial.airspeed"]) > 0.01 * p["initial.airspeed"] + 0.1:
            raise PlantError(f"JSBSim's trim of {condition} ended at {airspeed:.2f} m/s, not the initial airspeed")

    # ---- one communication step ---------------------------------------------------------------

    def heading_setpoint_for(self, course: float) -> float:
        """The heading that flies `course` over ground in the known wind (wind triangle), or the
        course itself without wind correction."""
        if not self.p["autopilot.windCorrection"]:
            return course
        wn, we, _ = self.wind
        cross = -wn * math.sin(course) + we * math.cos(course)  # wind across the desired track
        airspeed = max(self.airspeed(), 1.0)
        return course - math.asin(max(-1.0, min(1.0, cross / airspeed)))

    def step(self, time: float, step_size: float, command) -> None:
        airspeed_c, course_c, altitude_c = command
        self.command = command
        fdm, p = self.fdm, self.p
        self.heading_setpoint = wrap(self.heading_setpoint_for(course_c))
        fdm["ap/heading_setpoint"] = math.degrees(self.heading_setpoint) % 360.0  # the hold wraps 0..360 errors
        fdm["ap/altitude_setpoint"] = altitude_c / FT
        # Steps to the end of the communication step, counted from the start: no drift of the clock.
        if self.start is None:
            self.start = time
        target = int(round((time + step_size - self.start) / self.dt))
        kp, ki = p["autothrottle.kp"], p["autothrottle.ki"]
        kh, kih = p["autothrottle.altitudeGain"], p["autothrottle.altitudeIntegralGain"]
        while self.steps < target:
            # PI on the airspeed error about the trim throttle, plus a proportional share of the
            # altitude error: a climb needs power the elevator-only altitude hold cannot find, and
            # without it the c172's weak hold lets speed and height swap in a +-20 m phugoid.
            error = airspeed_c - self.airspeed()
            height = altitude_c - self.altitude()
            unclipped = (self.throttle_trim + kp * error + ki * self.integral
                         + kh * height + kih * self.height_integral)
            # Anti-windup: integrate only when that does not push a saturated throttle further.
            pushing = ki * error + kih * height
            if not ((unclipped >= 1.0 and pushing > 0) or (unclipped <= 0.0 and pushing < 0)):
                self.integral += error * self.dt
                self.height_integral += height * self.dt
            self.throttle = min(1.0, max(0.0, unclipped))
            for i in range(self.engines):
                fdm[f"fcs/throttle-cmd-norm[{i}]"] = self.throttle
            if not fdm.run():
                raise PlantError(f"JSBSim stopped at t = {fdm.get_sim_time():.3f} s")
            self.steps += 1
        if self.altitude() < 0.0:
            raise PlantError(f"the aircraft hit the ground at t = {fdm.get_sim_time():.1f} s")

    # ---- outputs ------------------------------------------------------------------------------

    def airspeed(self):
        return self.fdm["velocities/vt-fps"] * FT

    def velocity(self):
        f = self.fdm
        return (f["velocities/v-north-fps"] * FT, f["velocities/v-east-fps"] * FT, f["velocities/v-down-fps"] * FT)

    def course(self):
        vn, ve, _ = self.velocity()
        return math.atan2(ve, vn)

    def heading(self):
        return wrap(self.fdm["attitude/psi-rad"])

    def altitude(self):
        return self.fdm["position/h-sl-meters"]

    def outputs(self) -> dict:
        f = self.fdm
        h = self.altitude()
        vn, ve, vd = self.velocity()
        wn, we, wd = self.wind
        return {
            "position.north": f["position/lat-geod-rad"] * (MERIDIAN_RADIUS + h),
            "position.east": f["position/long-gc-rad"] * (NORMAL_RADIUS + h),
            "position.down": -h,
            "velocity.north": vn, "velocity.east": ve, "velocity.down": vd,
            "wind.north": wn, "wind.east": we, "wind.down": wd,
            "airspeed": self.airspeed(),
            "course": math.atan2(ve, vn),
            "heading": self.heading(),
            "roll": f["attitude/phi-rad"],
            "flightPathAngle": math.atan2(-vd, math.hypot(vn, ve)),
            "altitude": h,
            "pitch": f["attitude/theta-rad"],
            "throttle": self.throttle,
            "autopilot.headingSetpoint": self.heading_setpoint,
        }

    def close(self):
        if getattr(self, "_tmp", None):
            shutil.rmtree(self._tmp, ignore_errors=True)
            self._tmp = None

    def __del__(self):  # fmi2Reset drops the instance without fmi2Terminate
        self.close()


class JsbsimPlant(Fmi2Slave):
    author = "uav-track-fmu"
    description = ("A JSBSim aircraft under its own JSBSim autopilot (heading and altitude holds) and an "
                   "autothrottle, with UavPlant's interface names")

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.values = {}
        self.aircraft = None
        for name, (start, text) in PARAMETERS.items():
            self._register(name, start, text, Fmi2Causality.parameter, Fmi2Variability.fixed)
        for name, (start, text) in INPUTS.items():
            self._register(name, start, text, Fmi2Causality.input, Fmi2Variability.continuous)
        for name, text in OUTPUTS.items():
            self._register(name, 0.0, text, Fmi2Causality.output, Fmi2Variability.continuous)
        self._outputs_at_start()

    def _register(self, name, start, text, causality, variability):
        self.values[name] = start
        kind = String if isinstance(start, str) else Boolean if isinstance(start, bool) else Real
        getter = lambda n=name: self.values[n]  # noqa: E731
        setter = None if causality == Fmi2Causality.output else (lambda v, n=name: self.values.__setitem__(n, v))
        extra = {"start": start} if causality != Fmi2Causality.output else {}
        self.register_variable(kind(name, causality=causality, variability=variability, description=text,
                                    getter=getter, setter=setter, **extra), nested=False)

    def _outputs_at_start(self):
        """Outputs before initialization: the initial point, flying straight at the start values."""
        v = self.values
        chi, va = v["initial.heading"], v["initial.airspeed"]
        wn, we, wd = v["environment.windNorth"], v["environment.windEast"], v["environment.windDown"]
        v.update({"position.north": v["initial.north"], "position.east": v["initial.east"],
                  "position.down": -v["initial.altitude"], "velocity.north": va * math.cos(chi) + wn,
                  "velocity.east": va * math.sin(chi) + we, "velocity.down": wd, "wind.north": wn,
                  "wind.east": we, "wind.down": wd, "airspeed": va, "course": chi, "heading": chi, "roll": 0.0,
                  "flightPathAngle": 0.0, "altitude": v["initial.altitude"], "pitch": 0.0, "throttle": 0.0,
                  "autopilot.headingSetpoint": chi})

    def exit_initialization_mode(self):
        if self.aircraft is not None:
            self.aircraft.close()
        try:
            self.aircraft = Aircraft({n: self.values[n] for n in PARAMETERS})
        except Exception as error:  # noqa: BLE001 - every refusal must reach the master as one message
            self.log(f"fmi2ExitInitializationMode: {error}", Fmi2Status.error)
            self._before_raising()
            # The only way PythonFMU lets this call fail: an exception, reported as fmi2Fatal.
            raise
        self.values.update(self.aircraft.outputs())

    def _before_raising(self):
        """PythonFMU 0.7.0 releases the class, the instance and its log queue when it handles an
        exception, and again in fmi2FreeInstance: one extra reference each makes the second
        release the real one instead of a use-after-free (a crash at the next garbage
        collection of the master's process)."""
        if getattr(self, "_compensated", False):
            return
        self._compensated = True
        for obj in (type(self), self, self.log_queue):
            ctypes.pythonapi.Py_IncRef(ctypes.py_object(obj))

    def do_step(self, current_time, step_size):
        # Never raise here (see _before_raising): a refused step returns False (fmi2Error).
        v = self.values
        command = (v["command.airspeed"], v["command.course"], v["command.altitude"])
        if self.aircraft is None:
            self.log("fmi2DoStep: the aircraft was not initialized", Fmi2Status.error)
            return False
        if not all(math.isfinite(c) for c in command):
            self.log(f"fmi2DoStep: a command is not finite: {command}", Fmi2Status.error)
            return False
        try:
            self.aircraft.step(current_time, step_size, command)
        except Exception as error:  # noqa: BLE001
            self.log(f"fmi2DoStep: {error}", Fmi2Status.error)
            return False
        v.update(self.aircraft.outputs())
        return True

    def terminate(self):
        if self.aircraft is not None:
            self.aircraft.close()
