"""The Couette start-up's series solution (verification/couette_startup/evaluate.py) against what
defines it: zero at t = 0 inside the channel, the linear steady profile for large t, the plates'
velocities at all times, and the diffusion equation u_t = nu u_yy in between."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]


def couette():
    spec = importlib.util.spec_from_file_location("couette_evaluate", ROOT / "verification" / "couette_startup" / "evaluate.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


U, H, NU = 1.5, 2.0, 0.1


def test_series_starts_at_rest_and_ends_linear() -> None:
    series = couette().series
    y = np.linspace(0.05 * H, 0.9 * H, 50)
    assert np.max(np.abs(series(y, 0.0, U, H, NU, n_terms=20000))) < 2e-3 * U  # a Fourier series: slow at t = 0
    assert np.max(np.abs(series(y, 1e3 * H**2 / NU, U, H, NU) - U * y / H)) < 1e-12
    assert np.allclose(series(np.array([0.0, H]), 0.3, U, H, NU), [0.0, U], atol=1e-12)
    # the top plate drags the fluid forward: u grows with t everywhere inside
    assert np.all(np.diff([series(y, t, U, H, NU) for t in (0.1, 1.0, 10.0)], axis=0) > 0.0)


def test_series_solves_the_diffusion_equation() -> None:
    series = couette().series
    y, t, dt, dy = np.linspace(0.1, 0.9, 9) * H, 0.5, 1e-5, 1e-3
    u_t = (series(y, t + dt, U, H, NU) - series(y, t - dt, U, H, NU)) / (2 * dt)
    u_yy = (series(y + dy, t, U, H, NU) - 2 * series(y, t, U, H, NU) + series(y - dy, t, U, H, NU)) / dy**2
    assert np.max(np.abs(u_t - NU * u_yy)) < 1e-4 * np.max(np.abs(u_t))
    # the modes are far from negligible at t = 0.5: the check has teeth
    assert np.max(np.abs(u_t)) > 1e-2 * U * NU / H**2
