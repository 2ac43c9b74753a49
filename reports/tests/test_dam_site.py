"""The dam-site measurements on data with known answers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sluice_vv.dam_site import mean_rate, profile_distance, ritter_dam_site_end, ritter_discharge, surface_height


def test_ritter_values() -> None:
    # h = 4/9, u = 2/3 sqrt(g): q = 8/27 sqrt(g) at d = 1
    assert ritter_discharge(9.81, 1.0) == pytest.approx(4 / 9 * 2 / 3 * math.sqrt(9.81), rel=1e-14)
    assert ritter_discharge(9.81, 4.0) == pytest.approx(8 * ritter_discharge(9.81, 1.0), rel=1e-14)
    assert ritter_dam_site_end(1.0, 9.81) * math.sqrt(9.81) == pytest.approx(1.8371, rel=1e-4)


def test_ritter_end_is_where_the_reflected_characteristic_reaches_the_dam() -> None:
    # Integrate dx/dt = (4 c0 + x/t) / 3 from the back wall (x = -1 at t = 1/c0) to x = 0.
    c0 = math.sqrt(9.81)
    t, x, dt = 1 / c0, -1.0, 1e-6
    while x < 0:
        x += dt * (4 * c0 + x / t) / 3
        t += dt
    assert t == pytest.approx(ritter_dam_site_end(1.0, 9.81), rel=1e-4)


def test_surface_height_of_a_lattice_wedge() -> None:
    dr = 0.02
    xs, ys = np.meshgrid(np.arange(dr / 2, 1, dr), np.arange(dr / 2, 1, dr))
    x = np.column_stack([xs.ravel(), ys.ravel()])
    x = x[x[:, 1] < 0.5 + 0.3 * x[:, 0]]  # a sloping surface
    edges = np.arange(0, 1 + 1e-9, 0.1)
    h = surface_height(x, edges, dr)
    centres = 0.5 * (edges[1:] + edges[:-1])
    # The highest particle of a column lies within one dr of the surface at the column's right end.
    assert np.all(np.abs(h - (0.5 + 0.3 * (centres + 0.05))) <= dr)
    assert surface_height(np.zeros((0, 2)), edges, dr).sum() == 0.0


def test_distance_and_rate() -> None:
    assert profile_distance(np.array([1.0, 2.0]), np.array([1.5, 1.0])) == (0.75, 1.0)
    t = np.linspace(0, 2, 21)
    assert mean_rate(t, 3.0 * t + 1.0, 0.5, 1.5) == pytest.approx(3.0, rel=1e-12)
    assert math.isnan(mean_rate(t, t, 5.0, 6.0))
