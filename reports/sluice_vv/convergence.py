"""Observed order of convergence from errors measured on a sequence of resolutions.

A verification case runs the solver at several smoothing lengths h, measures an
error against a reference, and compares the observed order p in err ~ C h^p
with the order the scheme is supposed to reach. Bad inputs (NaN from a crashed
run, an error of exactly zero from a broken comparison) are rejected loudly
instead of being dropped, because silently fitting fewer levels hides failures.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np


class ConvergenceError(ValueError):
    """Raised when the data cannot support a meaningful convergence estimate."""


@dataclass(frozen=True)
class FitResult:
    """Least-squares power-law fit err = constant * h**order (residual in log space)."""

    order: float
    constant: float
    n_levels: int
    residual_rms: float


def _validated(h: Sequence[float], err: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """Return (h, err) as float arrays sorted by decreasing h, or raise ConvergenceError."""
    h_arr = np.asarray(h, dtype=float)
    e_arr = np.asarray(err, dtype=float)
    if h_arr.ndim != 1 or e_arr.ndim != 1:
        raise ConvergenceError("h and err must be one-dimensional sequences")
    if h_arr.size != e_arr.size:
        raise ConvergenceError(
            f"h and err have different lengths ({h_arr.size} vs {e_arr.size})"
        )
    if h_arr.size < 2:
        raise ConvergenceError(
            f"need at least 2 resolution levels for a convergence estimate, got {h_arr.size}"
        )
    if not np.all(np.isfinite(h_arr)) or np.any(h_arr <= 0.0):
        raise ConvergenceError(f"every h must be finite and > 0, got {h_arr.tolist()}")
    if not np.all(np.isfinite(e_arr)):
        raise ConvergenceError(f"error contains NaN or inf: {e_arr.tolist()}")
    if np.any(e_arr < 0.0):
        raise ConvergenceError(f"error must be non-negative, got {e_arr.tolist()}")
    if np.any(e_arr == 0.0):
        zero_h = h_arr[e_arr == 0.0].tolist()
        raise ConvergenceError(
            f"error is exactly zero at h = {zero_h}; a log-log fit is undefined "
            "(check that the error is really being measured)"
        )
    # Equal h values make the slope between them undefined.
    if np.unique(h_arr).size != h_arr.size:
        raise ConvergenceError(f"h values must be distinct, got {h_arr.tolist()}")
    order = np.argsort(-h_arr, kind="stable")
    return h_arr[order], e_arr[order]


def fit_order(
    h: Sequence[float], err: Sequence[float], n_finest: int | None = None
) -> FitResult:
    """Fit log(err) = log(C) + p log(h) over the n_finest smallest h (all levels if None).

    Using only the finest levels keeps pre-asymptotic coarse runs from biasing p.
    """
    h_sorted, e_sorted = _validated(h, err)
    if n_finest is not None:
        if n_finest < 2:
            raise ConvergenceError(f"n_finest must be at least 2, got {n_finest}")
        if n_finest > h_sorted.size:
            raise ConvergenceError(
                f"n_finest = {n_finest} exceeds the {h_sorted.size} available levels"
            )
        h_sorted, e_sorted = h_sorted[-n_finest:], e_sorted[-n_finest:]

    x = np.log(h_sorted)
    y = np.log(e_sorted)
    # Centring the abscissa keeps the slope exact to rounding for a perfect power law.
    x_mean, y_mean = x.mean(), y.mean()
    dx = x - x_mean
    slope = float(np.dot(dx, y - y_mean) / np.dot(dx, dx))
    intercept = float(y_mean - slope * x_mean)
    residual = y - (intercept + slope * x)
    return FitResult(
        order=slope,
        constant=math.exp(intercept),
        n_levels=int(h_sorted.size),
        residual_rms=float(np.sqrt(np.mean(residual**2))),
    )


def local_orders(h: Sequence[float], err: Sequence[float]) -> list[float]:
    """Order between consecutive levels, coarse to fine: log(e_i/e_{i+1}) / log(h_i/h_{i+1}).

    A drifting sequence shows whether the finest levels are in the asymptotic range.
    """
    h_sorted, e_sorted = _validated(h, err)
    return [
        math.log(e_sorted[i] / e_sorted[i + 1]) / math.log(h_sorted[i] / h_sorted[i + 1])
        for i in range(h_sorted.size - 1)
    ]
