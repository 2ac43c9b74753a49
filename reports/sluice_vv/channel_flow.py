"""Measurements on a straight channel through openings, from particle snapshots: the frame along
the channel, the streamwise pressure slope, the velocity profile against plane Poiseuille flow, the
discharge through internal sections and the particle count's fluctuation and drift.

Plain numpy on arrays, so that each measurement is tested on synthetic fields
(reports/tests/test_channel_flow.py) before it judges a run."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ChannelFrame:
    """A channel whose bottom wall starts at origin and runs along angle_degrees; s is the distance
    along it from the inlet, n across it from the bottom wall."""

    origin: tuple[float, float] = (0.0, 0.0)
    angle_degrees: float = 0.0

    def axes(self) -> tuple[np.ndarray, np.ndarray]:
        a = math.radians(self.angle_degrees)
        return np.array([math.cos(a), math.sin(a)]), np.array([-math.sin(a), math.cos(a)])

    def coordinates(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(s, n) of the points x, shape (N, 2)."""
        e, n = self.axes()
        r = np.asarray(x, dtype=float)[:, :2] - np.asarray(self.origin)
        return r @ e, r @ n

    def components(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(u_s, u_n) of the vectors u, shape (N, 2)."""
        e, n = self.axes()
        v = np.asarray(u, dtype=float)[:, :2]
        return v @ e, v @ n


def poiseuille_profile(n: np.ndarray, mean_speed: float, width: float) -> np.ndarray:
    """Plane Poiseuille u(n) = 6 U n (H - n) / H^2, mean U over the width H."""
    return 6.0 * mean_speed * n * (width - n) / width**2


def poiseuille_slope(mu: float, mean_speed: float, width: float) -> float:
    """dp/ds of fully developed plane Poiseuille flow: -12 mu U / H^2."""
    return -12.0 * mu * mean_speed / width**2


def pressure_slope(s: np.ndarray, p: np.ndarray, s_min: float, s_max: float) -> float:
    """Least-squares dp/ds over the particles with s_min < s < s_max."""
    m = (s > s_min) & (s < s_max)
    if np.count_nonzero(m) < 2:
        return math.nan
    return float(np.polyfit(s[m], p[m], 1)[0])


def profile_error(n: np.ndarray, u_s: np.ndarray, mean_speed: float, width: float) -> float:
    """RMS of u_s - Poiseuille over the given particles, relative to the peak speed 1.5 U."""
    if len(n) == 0:
        return math.nan
    diff = u_s - poiseuille_profile(n, mean_speed, width)
    return float(np.sqrt(np.mean(diff**2)) / (1.5 * mean_speed))


def section_discharge(s: np.ndarray, u_s: np.ndarray, volume: float, at: float, half_width: float) -> float:
    """Discharge per unit depth through the section s = at, as the volume flux of the particles in
    the slab |s - at| < half_width: sum_b V_b u_s,b / (2 half_width). Exact for any profile u(n)
    on a lattice whose columns fill the slab evenly."""
    m = np.abs(s - at) < half_width
    return float(np.sum(u_s[m]) * volume / (2.0 * half_width))


def count_fluctuation(counts: np.ndarray) -> float:
    """max - min of the particle count over a window."""
    c = np.asarray(counts, dtype=float)
    return float(c.max() - c.min()) if len(c) else math.nan


def count_drift(times: np.ndarray, counts: np.ndarray) -> float:
    """The change of the particle count over the window from its least-squares trend: a count that
    is stationary apart from the release cycle has |drift| well below one cross-section layer."""
    t, c = np.asarray(times, dtype=float), np.asarray(counts, dtype=float)
    if len(t) < 2 or t[-1] <= t[0]:
        return math.nan
    return float(np.polyfit(t, c, 1)[0] * (t[-1] - t[0]))
