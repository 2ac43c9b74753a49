"""Measurements for a dam break cut at the dam site: the free-surface height over columns of a
region, the distance between two such profiles, a discharge from a cumulative volume, and Ritter's
dam-site discharge. Plain numpy, tested on synthetic data in reports/tests/test_dam_site.py."""

from __future__ import annotations

import math

import numpy as np


def ritter_discharge(g: float, depth: float) -> float:
    """Discharge per unit width through the dam site of Ritter's dry-bed dam break:
    h = 4 d / 9, u = 2 sqrt(g d) / 3, q = (8 / 27) sqrt(g) d^(3/2) (shared/reference_data/README.md)."""
    return 8.0 / 27.0 * math.sqrt(g) * depth**1.5


def ritter_dam_site_end(depth: float, g: float) -> float:
    """Time until which Ritter's solution holds at the dam site of a reservoir of length `depth`
    (the square column): the negative wave reflects at the back wall at t = L / c0 and its leading
    characteristic, dx/dt = u + c = (4 c0 + x/t) / 3 in the fan, reaches x = 0 at t = 1.5^1.5 L / c0."""
    return 1.5**1.5 * depth / math.sqrt(g * depth)


def surface_height(x: np.ndarray, edges: np.ndarray, dr: float) -> np.ndarray:
    """Height of the fluid in each column [edges[i], edges[i+1]): the highest particle plus dr / 2
    (a particle carries the volume of a dr x dr cell); 0 for an empty column."""
    h = np.zeros(len(edges) - 1)
    for i in range(len(h)):
        m = (x[:, 0] >= edges[i]) & (x[:, 0] < edges[i + 1])
        if np.any(m):
            h[i] = x[m, 1].max() + 0.5 * dr
    return h


def profile_distance(h_a: np.ndarray, h_b: np.ndarray) -> tuple[float, float]:
    """(mean, max) of |h_a - h_b| over the columns."""
    d = np.abs(np.asarray(h_a) - np.asarray(h_b))
    return float(d.mean()), float(d.max())


def mean_rate(t: np.ndarray, cumulative: np.ndarray, t_from: float, t_to: float) -> float:
    """The least-squares slope of cumulative(t) over t_from <= t <= t_to: a mean discharge when
    cumulative is the volume that has left."""
    t, c = np.asarray(t, dtype=float), np.asarray(cumulative, dtype=float)
    m = (t >= t_from) & (t <= t_to)
    if np.count_nonzero(m) < 2:
        return math.nan
    return float(np.polyfit(t[m], c[m], 1)[0])
