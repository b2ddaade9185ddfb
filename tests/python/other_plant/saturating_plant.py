"""SaturatingPlant: a stand-in for a general-aviation aircraft under its own autopilot (JSBSim's
c172x under c172ap, issue 17), for the identify command -- a point mass whose loops are of
higher order than first and saturate:

* course: heading hold by bank, phi_c = clip(K wrap(chi_c - chi), +-max_bank), through a
  first-order bank lag (bank_lag, s), and the heading turns at psi' = g tan(phi)/V_a; in wind
  the ground track follows the heading (wind triangle). Second order, bank-limited: a steady
  turn is flyable up to g tan(max_bank)/V_a and its course lag is bank/K = T (g/V) atan(V psi'/g)
  with T = V0/(g K) (``course_time_constant`` at ``airspeed0``);
* airspeed: a slow throttle, V_a' = clip((V_c - V_a)/airspeed_time_constant, +-max_acceleration);
* altitude: climb-rate command clip((h_c - h)/altitude_time_constant, +-max_climb_rate) through a
  1 s lag;
* a start transient that the hold commands do not see (a decaying "phugoid" of the altitude and
  airspeed outputs, ``wobble_*``; ``wobble_decay`` = 0 never decays), for the settle detection.

UavPlant's variable names (command.*, position.*, velocity.*, wind.*, airspeed, course, heading,
roll, altitude), so no name map is needed. NED frame, altitude = -position.down.
"""

import math

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

G = 9.80665


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


class SaturatingPlant(Fmi2Slave):
    description = "Point mass under a bank-limited second-order heading hold and a slow throttle"

    PARAMETERS = {
        "environment.windNorth": 0.0, "environment.windEast": 0.0,
        "initial.north": 0.0, "initial.east": 0.0, "initial.altitude": 1000.0,
        "initial.airspeed": 30.0, "initial.heading": 0.0,
        "course_time_constant": 6.0,  # s, T = V0/(g K) at initial.airspeed
        "max_bank": math.radians(30.0), "bank_lag": 2.0,
        "airspeed_time_constant": 25.0, "max_acceleration": 0.4,
        "altitude_time_constant": 4.0, "max_climb_rate": 3.0,
        "wobble_altitude": 0.0, "wobble_airspeed": 0.0, "wobble_period": 20.0, "wobble_decay": 15.0,
    }
    INPUTS = ("command.airspeed", "command.course", "command.altitude")
    OUTPUTS = ("position.north", "position.east", "position.down", "velocity.north", "velocity.east",
               "velocity.down", "wind.north", "wind.east", "wind.down", "airspeed", "course", "heading",
               "roll", "altitude")

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._v = dict(self.PARAMETERS)
        self._v.update({"command.airspeed": 30.0, "command.course": 0.0, "command.altitude": 1000.0})
        for name in self.OUTPUTS:
            self._v[name] = 0.0
        for name in self.PARAMETERS:
            self.register_variable(self._real(name, Fmi2Causality.parameter, Fmi2Variability.tunable))
        for name in self.INPUTS:
            self.register_variable(self._real(name, Fmi2Causality.input, Fmi2Variability.continuous))
        for name in self.OUTPUTS:
            self.register_variable(self._real(name, Fmi2Causality.output, Fmi2Variability.continuous))
        self._reset()

    def _real(self, name, causality, variability):
        return Real(name, causality=causality, variability=variability,
                    getter=lambda n=name: self._v[n], setter=lambda x, n=name: self._v.__setitem__(n, float(x)))

    def _reset(self):
        p = self._v
        self.t = 0.0
        # state: north, east, altitude, airspeed, heading, bank, climb rate
        self.x = [p["initial.north"], p["initial.east"], p["initial.altitude"], p["initial.airspeed"],
                  p["initial.heading"], 0.0, 0.0]
        self._outputs()

    def exit_initialization_mode(self):
        self._reset()

    def _ground(self, airspeed, heading):
        p = self._v
        return (airspeed * math.cos(heading) + p["environment.windNorth"],
                airspeed * math.sin(heading) + p["environment.windEast"])

    def _derivatives(self, x):
        p = self._v
        n, e, h, v, psi, phi, climb = x
        vn, ve = self._ground(v, psi)
        chi = math.atan2(ve, vn)
        k = p["initial.airspeed"] / (G * p["course_time_constant"])
        bank_c = max(-p["max_bank"], min(p["max_bank"], k * wrap(p["command.course"] - chi)))
        a = max(-p["max_acceleration"], min(p["max_acceleration"],
                                             (p["command.airspeed"] - v) / p["airspeed_time_constant"]))
        climb_c = max(-p["max_climb_rate"], min(p["max_climb_rate"],
                                                 (p["command.altitude"] - h) / p["altitude_time_constant"]))
        return (vn, ve, climb, a, G * math.tan(phi) / max(v, 1.0), (bank_c - phi) / p["bank_lag"], climb_c - climb)

    def do_step(self, current_time, step_size):
        n = max(1, int(math.ceil(step_size / 0.02 - 1e-9)))
        h = step_size / n
        x = self.x
        for _ in range(n):  # RK4
            k1 = self._derivatives(x)
            k2 = self._derivatives([a + h / 2 * b for a, b in zip(x, k1)])
            k3 = self._derivatives([a + h / 2 * b for a, b in zip(x, k2)])
            k4 = self._derivatives([a + h * b for a, b in zip(x, k3)])
            x = [a + h / 6 * (b + 2 * c + 2 * d + f) for a, b, c, d, f in zip(x, k1, k2, k3, k4)]
        x[4] = wrap(x[4])
        self.x = x
        self.t = current_time + step_size
        self._outputs()
        return True

    def _wobble(self):
        p = self._v
        decay = math.exp(-self.t / p["wobble_decay"]) if p["wobble_decay"] > 0 else 1.0
        s = math.sin(2 * math.pi * self.t / p["wobble_period"]) * decay
        return p["wobble_altitude"] * s, p["wobble_airspeed"] * s

    def _outputs(self):
        p = self._v
        n, e, h, v, psi, phi, climb = self.x
        dh, dv = self._wobble()
        vn, ve = self._ground(v, psi)
        p.update({"position.north": n, "position.east": e, "position.down": -(h + dh), "altitude": h + dh,
                  "velocity.north": vn, "velocity.east": ve, "velocity.down": -climb,
                  "wind.north": p["environment.windNorth"], "wind.east": p["environment.windEast"], "wind.down": 0.0,
                  "airspeed": v + dv, "course": math.atan2(ve, vn), "heading": psi, "roll": phi})
