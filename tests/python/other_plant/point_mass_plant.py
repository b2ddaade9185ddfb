"""PointMassPlant: a second plant for TrackingController.fmu, with other variable names and a
much simpler "autopilot" -- a kinematic point mass whose airspeed, ground-track course and
altitude follow their commands through first-order lags (with a turn-rate and a climb-rate
limit), in a steady wind. Packed into an FMU with PythonFMU (see build_plants.py).

Names: inputs cmd_airspeed (m/s), cmd_course (rad), cmd_alt (m); outputs pos_n, pos_e, pos_d,
alt (m), vel_n, vel_e, vel_d (m/s, ground velocity), wind_n, wind_e, wind_d (m/s, the true wind
as the plant's "estimate"), airspeed, course. NED frame, altitude = -pos_d.
"""

import math

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


class PointMassPlant(Fmi2Slave):
    description = "Kinematic point mass with first-order airspeed, course and altitude lags"
    #: Whether the ground velocity is an output (the variant without it tests the controller's
    #: useVelocityInput = false).
    velocity_outputs = True

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        # parameters
        self.wind_north, self.wind_east = 0.0, 0.0
        self.tau_airspeed, self.tau_course, self.tau_alt = 1.0, 0.5, 1.0
        self.max_turn_rate = 0.6  # rad/s (about 43 deg of bank at 15 m/s)
        self.max_climb_rate = 4.0  # m/s
        self.north0, self.east0, self.alt0, self.airspeed0, self.course0 = -60.0, -40.0, 100.0, 15.0, 0.0
        # inputs
        self.cmd_airspeed, self.cmd_course, self.cmd_alt = 15.0, 0.0, 100.0
        # state and outputs
        self._reset_state()
        P = dict(causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable)
        for name in ("wind_north", "wind_east", "tau_airspeed", "tau_course", "tau_alt",
                     "max_turn_rate", "max_climb_rate", "north0", "east0", "alt0", "airspeed0", "course0"):
            self.register_variable(Real(name, **P))
        for name in ("cmd_airspeed", "cmd_course", "cmd_alt"):
            self.register_variable(Real(name, causality=Fmi2Causality.input, variability=Fmi2Variability.continuous))
        outputs = ["pos_n", "pos_e", "pos_d", "alt", "airspeed", "course", "wind_n", "wind_e", "wind_d"]
        if self.velocity_outputs:
            outputs += ["vel_n", "vel_e", "vel_d"]
        for name in outputs:
            self.register_variable(Real(name, causality=Fmi2Causality.output, variability=Fmi2Variability.continuous))

    def _reset_state(self):
        self.pos_n, self.pos_e, self.alt = getattr(self, "north0", -60.0), getattr(self, "east0", -40.0), getattr(self, "alt0", 100.0)
        self.airspeed, self.course = getattr(self, "airspeed0", 15.0), getattr(self, "course0", 0.0)
        self.climb = 0.0
        self._outputs()

    def exit_initialization_mode(self):
        self._reset_state()

    def _ground_velocity(self, airspeed, course):
        """Ground velocity along `course` for `airspeed` in the wind (wind triangle)."""
        wn, we = self.wind_north, self.wind_east
        un, ue = math.cos(course), math.sin(course)
        along = wn * un + we * ue
        cross = -wn * ue + we * un
        ground_speed = along + math.sqrt(max(airspeed**2 - cross**2, 0.0))
        return ground_speed * un, ground_speed * ue

    def _derivatives(self, x):
        n, e, h, v, chi = x
        vdot = (self.cmd_airspeed - v) / self.tau_airspeed
        chidot = max(-self.max_turn_rate, min(self.max_turn_rate, wrap(self.cmd_course - chi) / self.tau_course))
        hdot = max(-self.max_climb_rate, min(self.max_climb_rate, (self.cmd_alt - h) / self.tau_alt))
        vn, ve = self._ground_velocity(v, chi)
        return (vn, ve, hdot, vdot, chidot)

    def do_step(self, current_time, step_size):
        n = max(1, int(math.ceil(step_size / 0.01 - 1e-9)))
        h = step_size / n
        x = (self.pos_n, self.pos_e, self.alt, self.airspeed, self.course)
        for _ in range(n):  # RK4
            k1 = self._derivatives(x)
            k2 = self._derivatives(tuple(a + h / 2 * b for a, b in zip(x, k1)))
            k3 = self._derivatives(tuple(a + h / 2 * b for a, b in zip(x, k2)))
            k4 = self._derivatives(tuple(a + h * b for a, b in zip(x, k3)))
            x = tuple(a + h / 6 * (b + 2 * c + 2 * d + f) for a, b, c, d, f in zip(x, k1, k2, k3, k4))
        self.pos_n, self.pos_e, self.alt, self.airspeed, self.course = x
        self.course = wrap(self.course)
        self.climb = self._derivatives(x)[2]
        self._outputs()
        return True

    def _outputs(self):
        self.pos_d = -self.alt
        self.wind_n, self.wind_e, self.wind_d = getattr(self, "wind_north", 0.0), getattr(self, "wind_east", 0.0), 0.0
        if getattr(self, "wind_north", None) is not None:
            self.vel_n, self.vel_e = self._ground_velocity(self.airspeed, self.course)
        else:
            self.vel_n, self.vel_e = self.airspeed * math.cos(self.course), self.airspeed * math.sin(self.course)
        self.vel_d = -self.climb
