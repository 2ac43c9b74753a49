"""Tests for the observed-order fits: exact on power laws, robust to noise, loud on bad data."""

import math

import numpy as np
import pytest

from sluice_vv.convergence import ConvergenceError, FitResult, fit_order, local_orders

H = [0.1, 0.05, 0.025, 0.0125, 0.00625]


def power_law(h: list[float], c: float = 3.0, p: float = 2.5) -> list[float]:
    return [c * x**p for x in h]


def test_exact_power_law_fit() -> None:
    fit = fit_order(H, power_law(H))
    assert isinstance(fit, FitResult)
    assert abs(fit.order - 2.5) < 1e-12
    assert fit.constant == pytest.approx(3.0, rel=1e-10)
    assert fit.n_levels == len(H)
    assert fit.residual_rms < 1e-12


def test_exact_power_law_local_orders() -> None:
    orders = local_orders(H, power_law(H))
    assert len(orders) == len(H) - 1
    assert all(abs(p - 2.5) < 1e-12 for p in orders)


def test_unsorted_input_is_sorted_internally() -> None:
    perm = [3, 0, 4, 1, 2]
    h = [H[i] for i in perm]
    err = [power_law(H)[i] for i in perm]
    assert abs(fit_order(h, err).order - 2.5) < 1e-12
    assert all(abs(p - 2.5) < 1e-12 for p in local_orders(h, err))


def test_noisy_power_law() -> None:
    rng = np.random.default_rng(12345)
    h = np.geomspace(0.1, 0.1 / 2**6, 7)
    err = 3.0 * h**2.5 * (1.0 + 0.01 * rng.standard_normal(h.size))
    fit = fit_order(h, err)
    assert abs(fit.order - 2.5) < 0.1
    assert fit.residual_rms > 0.0


def test_n_finest_ignores_coarse_levels() -> None:
    # Coarse level is pre-asymptotic: only the three finest follow the power law.
    err = power_law(H)
    err[0] *= 10.0
    err[1] *= 3.0
    assert abs(fit_order(H, err, n_finest=3).order - 2.5) < 1e-12
    assert fit_order(H, err, n_finest=3).n_levels == 3
    assert abs(fit_order(H, err).order - 2.5) > 0.1


@pytest.mark.parametrize(
    "h, err",
    [([0.1], [1.0]), ([], [])],
)
def test_too_few_levels(h: list[float], err: list[float]) -> None:
    with pytest.raises(ConvergenceError, match="at least 2"):
        fit_order(h, err)
    with pytest.raises(ConvergenceError, match="at least 2"):
        local_orders(h, err)


def test_n_finest_too_small_or_too_large() -> None:
    with pytest.raises(ConvergenceError):
        fit_order(H, power_law(H), n_finest=1)
    with pytest.raises(ConvergenceError):
        fit_order(H, power_law(H), n_finest=len(H) + 1)


@pytest.mark.parametrize("bad", [math.nan, math.inf])
def test_non_finite_error_raises(bad: float) -> None:
    err = power_law(H)
    err[2] = bad
    with pytest.raises(ConvergenceError, match="NaN or inf"):
        fit_order(H, err)
    with pytest.raises(ConvergenceError, match="NaN or inf"):
        local_orders(H, err)


def test_zero_error_raises() -> None:
    err = power_law(H)
    err[-1] = 0.0
    with pytest.raises(ConvergenceError, match="exactly zero"):
        fit_order(H, err)
    with pytest.raises(ConvergenceError, match="exactly zero"):
        local_orders(H, err)


def test_negative_error_raises() -> None:
    err = power_law(H)
    err[1] = -err[1]
    with pytest.raises(ConvergenceError, match="non-negative"):
        fit_order(H, err)


@pytest.mark.parametrize("bad_h", [0.0, -0.05])
def test_non_positive_h_raises(bad_h: float) -> None:
    h = list(H)
    h[1] = bad_h
    with pytest.raises(ConvergenceError, match="> 0"):
        fit_order(h, power_law(H))


def test_length_mismatch_raises() -> None:
    with pytest.raises(ConvergenceError, match="different lengths"):
        fit_order(H, power_law(H)[:-1])


def test_duplicate_h_raises() -> None:
    with pytest.raises(ConvergenceError, match="distinct"):
        local_orders([0.1, 0.1, 0.05], [1.0, 1.0, 0.25])


def test_is_a_value_error() -> None:
    assert issubclass(ConvergenceError, ValueError)
