"""The trajectory kinds of TrackingController.fmu, written again in numpy from their definitions
(docs/trajectories.md), independently of the Rust code, so that a master can judge a flight
against the true curve: each function returns eta_d(t) (NED, m) as an (n, 3) array.
"""

from __future__ import annotations

import math

import numpy as np

from uav_track.master import inclined_orbit

__all__ = ["inclined_orbit", "orbit", "line", "racetrack", "figure_eight", "weave", "write_csv",
           "racetrack_lap_time", "survey_racetrack_waypoints"]


def orbit(t, radius=200.0, ground_speed=15.0, altitude=100.0, amplitude=5.0, clockwise=False):
    """Eq. (16), flown clockwise (seen from above) with omega0 = -V_g/R."""
    w = ground_speed / radius * (-1.0 if clockwise else 1.0)
    t = np.asarray(t, dtype=float)
    return np.column_stack([radius * np.sin(w * t), radius * np.cos(w * t), -altitude + amplitude * np.sin(w * t)])


def line(t, north=0.0, east=0.0, altitude=100.0, course=0.0, ground_speed=15.0, climb_rate=0.0):
    t = np.asarray(t, dtype=float)
    return np.column_stack([north + ground_speed * math.cos(course) * t,
                            east + ground_speed * math.sin(course) * t,
                            -altitude - climb_rate * t])


def racetrack(t, length=1200.0, width=600.0, ground_speed=15.0, altitude=100.0, north=0.0, east=0.0,
              course=0.0, clockwise=False, ds=0.01):
    """Straights of `length`, half turns of 30 deg curvature ramp (kappa_m (3x^2 - 2x^3)), 120 deg
    of constant curvature kappa_m, 30 deg ramp out; kappa_m set so the straights are `width`
    apart; t = 0 in the middle of the first straight. Integrated here on a fine arc-length grid."""
    s, x, y = _racetrack_lap(length, width, clockwise, ds)
    total = s[-1]
    along = np.mod(ground_speed * np.asarray(t, dtype=float) + length / 2, total)
    lx, ly = np.interp(along, s, x), np.interp(along, s, y)
    c, sn = math.cos(course), math.sin(course)
    return np.column_stack([north + lx * c - ly * sn, east + lx * sn + ly * c, np.full_like(lx, -altitude)])


def _racetrack_lap(length, width, clockwise, ds):
    """One lap of the racetrack from the start of the first straight: arc length s and the
    centred (x, y) along it, on a grid of `ds` metres."""
    sigma = 1.0 if clockwise else -1.0

    def lap(kappa_m):
        ramp = 2 * (math.pi / 6) / kappa_m
        arc = (math.pi - 2 * math.pi / 6) / kappa_m
        pieces = [(length, lambda x: 0.0 * x), (ramp, lambda x: kappa_m * (3 * x**2 - 2 * x**3)),
                  (arc, lambda x: kappa_m + 0.0 * x), (ramp, lambda x: kappa_m * (3 * (1 - x) ** 2 - 2 * (1 - x) ** 3))]
        s_all, x_all, y_all = [np.zeros(1)], [np.zeros(1)], [np.zeros(1)]
        s0 = chi0 = x0 = y0 = 0.0
        for piece_len, kappa in pieces * 2:
            n = max(2, int(math.ceil(piece_len / ds)) + 1)
            u = np.linspace(0.0, piece_len, n)
            h = u[1] - u[0]
            k = sigma * kappa(u / piece_len)
            chi = chi0 + np.concatenate([[0.0], np.cumsum(0.5 * (k[1:] + k[:-1]) * h)])
            x = x0 + np.concatenate([[0.0], np.cumsum(0.5 * (np.cos(chi[1:]) + np.cos(chi[:-1])) * h)])
            y = y0 + np.concatenate([[0.0], np.cumsum(0.5 * (np.sin(chi[1:]) + np.sin(chi[:-1])) * h)])
            s_all.append(s0 + u[1:]), x_all.append(x[1:]), y_all.append(y[1:])
            s0, chi0, x0, y0 = s0 + piece_len, chi[-1], x[-1], y[-1]
        return np.concatenate(s_all), np.concatenate(x_all), np.concatenate(y_all)

    # Width of a half turn at kappa_m = 1 scales as 1/kappa_m.
    s, x, y = lap(1.0)
    half = np.searchsorted(s, s[-1] / 2)
    kappa_m = abs(y[half]) / width
    s, x, y = lap(kappa_m)
    return s, x - length / 2, y - sigma * width / 2


def figure_eight(t, length=1200.0, width=600.0, period=230.0, altitude=100.0, amplitude=5.0, north=0.0,
                 east=0.0, course=0.0, clockwise=False, warp=0.21):
    """Lemniscate of Gerono x = a sin(theta), y = (b/2) sin(2 theta), theta = phi - (warp/4) sin(4 phi),
    phi = 2 pi t / period."""
    a, b = length / 2, width
    phi = 2 * math.pi * np.asarray(t, dtype=float) / period
    th = phi - warp / 4 * np.sin(4 * phi)
    x, y = a * np.sin(th), (-1 if clockwise else 1) * b / 2 * np.sin(2 * th)
    c, s = math.cos(course), math.sin(course)
    return np.column_stack([north + x * c - y * s, east + x * s + y * c, -altitude + amplitude * np.sin(th)])


def weave(t, speed=15.0, amplitude=80.0, period=60.0, altitude=100.0, climb=10.0):
    """An analytic curve for waypoint files: north at `speed`, east weaving sinusoidally, the
    altitude rising and falling by `climb`."""
    t = np.asarray(t, dtype=float)
    w = 2 * math.pi / period
    return np.column_stack([speed * t, amplitude * np.sin(w * t), -altitude - climb * np.sin(0.5 * w * t)])


def write_csv(path, times, positions, decimals=None):
    """A waypoint file: header time,north,east,altitude; altitude = -down. Every digit of each
    value, or `decimals` of them (a file for people to read: 3 = ms and mm)."""

    def text(x):
        return repr(float(x)) if decimals is None else f"{round(float(x), decimals) + 0.0:.{decimals}f}"

    with open(path, "w") as f:
        f.write("time,north,east,altitude\n")
        for t, (n, e, d) in zip(times, positions):
            f.write(f"{text(t)},{text(n)},{text(e)},{text(-d)}\n")


def racetrack_lap_time(length=1200.0, width=600.0, ground_speed=15.0, ds=0.01):
    """Time of one lap of `racetrack`, s."""
    return float(_racetrack_lap(length, width, False, ds)[0][-1] / ground_speed)


def survey_racetrack_waypoints(length=1200.0, width=600.0, ground_speed=15.0):
    """The sample waypoint file packed into TrackingController.fmu's resources/
    (``fmus/tracking-controller/resources/survey-racetrack.csv``): one lap of `racetrack`
    (its defaults: 1200 m straights 600 m apart at 15 m/s, 100 m) sampled about every second,
    the last row on the first point, to fly with ``trajectory.loop = true``. Returns
    (times, positions). Written (to ms and mm) by::

        cd examples && ../.venv/bin/python -c "import trajectory_curves as c; \\
            c.write_csv('../fmus/tracking-controller/resources/survey-racetrack.csv', \\
                        *c.survey_racetrack_waypoints(), decimals=3)"
    """
    lap = racetrack_lap_time(length, width, ground_speed)
    times = np.linspace(0.0, lap, int(round(lap)) + 1)
    positions = racetrack(times, length=length, width=width, ground_speed=ground_speed)
    positions[-1] = positions[0]
    return times, positions
