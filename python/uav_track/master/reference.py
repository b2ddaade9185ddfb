"""Independent references a master judges a flight by: the paper's inclined orbit and the wind
components, computed here without the FMUs."""

from __future__ import annotations

import math

import numpy as np


def inclined_orbit(t, radius=200.0, ground_speed=15.0, altitude=100.0, amplitude=5.0):
    """The paper's reference eta_d(t), eq. (16), NED, as an (n, 3) array (defaults: Section
    III). Computed here, independently of the controller, so a master can judge the flight."""
    w = ground_speed / radius
    t = np.asarray(t, dtype=float)
    return np.column_stack([radius * np.sin(w * t), radius * np.cos(w * t), -altitude + amplitude * np.sin(w * t)])


def wind_vector(speed: float, from_deg: float) -> tuple[float, float]:
    """(north, east) components of a wind of `speed` blowing FROM `from_deg` (0 = north,
    270 = west: the paper's wind is ``wind_vector(3, 270) == (0, 3)``)."""
    to = math.radians(from_deg) + math.pi
    return speed * math.cos(to), speed * math.sin(to)
