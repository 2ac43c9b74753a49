"""The channel measurements on synthetic fields with known answers: a turned lattice carrying
plane Poiseuille flow and a linear pressure, and counts with a known trend."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sluice_vv.channel_flow import (ChannelFrame, count_drift, count_fluctuation, poiseuille_profile, poiseuille_slope,
                                    pressure_slope, profile_error, section_discharge)

DR, L, H, U = 0.05, 3.0, 1.0, 1.0


def turned_channel(angle: float, origin=(0.4, -0.2)):
    """Cell-centred lattice points of the channel in its own frame, turned by angle about origin."""
    s, n = np.meshgrid(np.arange(DR / 2, L, DR), np.arange(DR / 2, H, DR), indexing="ij")
    s, n = s.ravel(), n.ravel()
    a = math.radians(angle)
    e, nn = np.array([math.cos(a), math.sin(a)]), np.array([-math.sin(a), math.cos(a)])
    x = np.asarray(origin) + np.outer(s, e) + np.outer(n, nn)
    u = np.outer(poiseuille_profile(n, U, H), e)
    return s, n, x, u


@pytest.mark.parametrize("angle", [0.0, 30.0, -75.0])
def test_frame_recovers_the_channel_coordinates_and_components(angle: float) -> None:
    s, n, x, u = turned_channel(angle)
    frame = ChannelFrame((0.4, -0.2), angle)
    s2, n2 = frame.coordinates(x)
    us, un = frame.components(u)
    assert np.allclose(s2, s) and np.allclose(n2, n)
    assert np.allclose(us, poiseuille_profile(n, U, H)) and np.allclose(un, 0.0, atol=1e-14)


def test_exact_fields_measure_exactly() -> None:
    s, n, _, _ = turned_channel(0.0)
    mu = 0.1 * 1000.0
    p = poiseuille_slope(mu, U, H) * (s - L)
    assert pressure_slope(s, p, 0.5, 2.5) == pytest.approx(-1200.0, rel=1e-12)
    assert profile_error(n, poiseuille_profile(n, U, H), U, H) == pytest.approx(0.0, abs=1e-15)
    # The midpoint sum of the parabola on 20 cells: 1 + 1/(2 * 20^2) of U H (midpoint rule, f" = -12).
    q = section_discharge(s, poiseuille_profile(n, U, H), DR * DR, 1.5, DR)
    assert q == pytest.approx(U * H * (1 + 1 / (2 * (H / DR) ** 2)), rel=1e-12)


def test_a_wrong_field_is_measured_wrong() -> None:
    s, n, _, _ = turned_channel(0.0)
    plug = np.full_like(n, U)
    # A plug flow of the same discharge is off the parabola by sqrt(mean((1 - 6n(1-n))^2)) / 1.5 = 0.298.
    assert profile_error(n, plug, U, H) == pytest.approx(math.sqrt(0.2) / 1.5, rel=1e-2)
    assert section_discharge(s, 0.9 * plug, DR * DR, 1.5, DR) == pytest.approx(0.9, rel=1e-12)
    assert math.isnan(pressure_slope(s, s, 10.0, 11.0))


def test_count_drift_and_fluctuation() -> None:
    t = np.linspace(0.0, 2.0, 41)
    cycle = 10 * (np.arange(41) % 4 == 0)  # a layer released every fourth output
    assert count_fluctuation(1000 + cycle) == 10
    assert abs(count_drift(t, 1000 + cycle)) < 1.0
    assert count_drift(t, 1000 + 15 * t) == pytest.approx(30.0, rel=1e-9)
    assert math.isnan(count_drift(t[:1], np.array([3.0])))
