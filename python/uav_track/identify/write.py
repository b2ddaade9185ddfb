"""The identify command's parameter set (``uav-track identify``, uav_track.identify.autopilot): the controller's
declared ranges read from its model description, the identified values clipped into them (with
a message), what the aircraft with its autopilot can do mapped onto the design model's envelope
and airframe, and the set tried on the controller (its fmi2ExitInitializationMode, in the plant's wind, must pass).

The mapping, with U = USABLE (the share of a measured limit the design model may use) and V0
the trim airspeed:

* bank limit phi_max (the largest |roll| of a turn pinned at its limit; without a roll output
  atan(V0 w_max/g) from the largest turn rate w_max)  ->  envelope.maxRoll = atan(U tan phi_max)
  (the design model turns at most at U w_max at V0);
* roll-rate limit p_max (the largest |roll rate| of that turn)  ->  envelope.maxRollRate = U p_max;
* climb-rate limit hdot_max (a big altitude step's rate that did not grow with the step)
  ->  envelope.maxFlightPathAngle = asin(U hdot_max / V0);
* acceleration limit a_max (a big airspeed step's)  ->  airframe.maxThrust = D(V0) + m U a_max,
  D(V0) the design model's own drag in level flight at V0 (airframe.mass m, wingArea,
  wingSpan, airDensity, parasiticDrag, oswaldEfficiency of the base set): the design model's
  excess thrust at V0 is then m U a_max. **Reported, written only with write_thrust**
  (``--thrust-limit``): on both JSBSim aircraft a design model held to the aircraft's own
  acceleration saturates all the time and tracks far worse (c310: 118 m instead of 12 m after
  two orbits; c172x: 275 m instead of 209 m) -- the law needs thrust beyond what the orbit
  takes to correct, and the aircraft gives it through its autothrottle's own lag;
* a limit written only where it is tighter than the base set's (the controller's declared
  start values, or --params FILE): identification never makes the design model faster.
"""

from __future__ import annotations

import math

from uav_track.identify.experiments import G, IdentificationError

USABLE = 0.8


class Declared:
    """The controller's parameters as declared in its model description: start, min, max."""

    def __init__(self, controller_fmu: str):
        from fmpy import read_model_description

        md = read_model_description(controller_fmu)
        self.variables = {v.name: v for v in md.modelVariables}

    def _number(self, name, attribute):
        v = self.variables[name]
        text = getattr(v, attribute)
        if text is None:
            return None
        if v.type == "Boolean":
            return str(text).lower() in ("true", "1")
        return float(text)

    def start(self, name):
        return self._number(name, "start")

    def largest(self, name):
        """The declared maximum of ``name`` (inf without one)."""
        hi = self._number(name, "max")
        return math.inf if hi is None else hi

    def clip(self, name: str, value: float, notes: list[str]) -> float:
        """``value`` inside the declared [min, max] of ``name``; a note says when it was cut."""
        if name not in self.variables:
            raise IdentificationError(f"the controller has no parameter {name!r}: it cannot be told this")
        lo, hi = self._number(name, "min"), self._number(name, "max")
        if hi is not None and value > hi:
            notes.append(f"{name}: identified {value:.4g}, above the controller's declared maximum {hi:g}: written as {hi:g}")
            return hi
        if lo is not None and value < lo:
            notes.append(f"{name}: identified {value:.4g}, below the controller's declared minimum {lo:g}: written as {lo:g}")
            return lo
        return value


def level_drag(airframe: dict, v0: float) -> float:
    """The design model's drag in level flight at v0 (the polar of src/airframe.rs)."""
    m, s, b = airframe["airframe.mass"], airframe["airframe.wingArea"], airframe["airframe.wingSpan"]
    rho, cd0, e = airframe["airframe.airDensity"], airframe["airframe.parasiticDrag"], airframe["airframe.oswaldEfficiency"]
    q = 0.5 * rho * v0 * v0
    cl = m * G / (q * s)
    return q * s * (cd0 + cl * cl / (math.pi * e * b * b / s))


def envelope(limits: dict, v0: float, base: dict, declared: Declared, notes: list[str],
             write_thrust: bool = False) -> dict:
    """The envelope/airframe entries the limits call for (see the module docstring): name ->
    (value, why), only where tighter than the base."""
    def current(name):
        return float(base.get(name, declared.start(name)))

    proposed = {}
    course = limits.get("course")
    if course is not None and course.saturated:
        if course.bank is not None:
            bank = course.bank
            why = f"bank limit {math.degrees(bank):.1f} deg"
        else:
            bank = math.atan(v0 * course.value / G)
            why = f"turn-rate limit {course.value:.3f} rad/s at {v0:.3g} m/s"
        proposed["envelope.maxRoll"] = (math.atan(USABLE * math.tan(bank)), why)
        if course.roll_rate is not None:
            proposed["envelope.maxRollRate"] = (USABLE * course.roll_rate, f"roll rate up to {course.roll_rate:.3f} rad/s")
    altitude = limits.get("altitude")
    if altitude is not None and altitude.saturated:
        proposed["envelope.maxFlightPathAngle"] = (
            math.asin(min(1.0, USABLE * altitude.value / v0)), f"climb-rate limit {altitude.value:.3g} m/s at {v0:.3g} m/s")
    airspeed = limits.get("airspeed")
    if airspeed is not None and airspeed.saturated:
        airframe = {n: current(n) for n in ("airframe.mass", "airframe.wingArea", "airframe.wingSpan",
                                             "airframe.airDensity", "airframe.parasiticDrag",
                                             "airframe.oswaldEfficiency")}
        drag = level_drag(airframe, v0)
        proposed["airframe.maxThrust"] = (
            drag + airframe["airframe.mass"] * USABLE * airspeed.value,
            f"acceleration limit {airspeed.value:.3g} m/s^2: drag {drag:.4g} N at {v0:.3g} m/s + m x {USABLE:g} x a")
    chosen = {}
    if not write_thrust and "airframe.maxThrust" in proposed:
        value, why = proposed.pop("airframe.maxThrust")
        notes.append(f"airframe.maxThrust: the aircraft's {why} corresponds to {value:.5g} N (base "
                     f"{current('airframe.maxThrust'):.5g} N); not written (--thrust-limit writes it)")
    for name, (value, why) in proposed.items():
        value = declared.clip(name, value, notes)
        if value < current(name) - 1e-9:
            chosen[name] = (float(f"{value:.5g}"), why)
        else:
            notes.append(f"{name}: the aircraft allows {value:.4g} ({why}); the base's {current(name):.4g} is already within it")
    return chosen


def try_on_controller(controller_fmu: str, controller: dict, wind: tuple[float, float]) -> str | None:
    """Initializes the controller with these start values and the wind the plant flew in on its
    wind.* inputs (the trajectory's feasibility is checked in that wind); None if its
    fmi2ExitInitializationMode passed, else the controller's message."""
    from uav_track.master import FMICallException, Slave

    c = Slave(controller_fmu, "controller")
    try:
        c.instantiate()
        c.setup_experiment(0.0)
        c.set_many(controller)
        c.enter_initialization_mode()
        c.set_many({"wind.north": wind[0], "wind.east": wind[1]})
        c.exit_initialization_mode()
    except FMICallException as e:
        errors = [m.message for m in c.log if m.status >= 3]
        return errors[-1] if errors else str(e)
    finally:
        c.free()
    return None
