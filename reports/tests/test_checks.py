"""Tests for one-sided checks: boundaries pass, NaN/None never passes."""

import dataclasses
import math

import numpy as np
import pytest

from sluice_vv.checks import Check, at_least, at_most, failed


def test_at_least_boundary() -> None:
    assert at_least("c", "order", 1.8, 1.8).passed
    assert at_least("c", "order", 2.7, 1.8).passed
    assert not at_least("c", "order", 1.7999, 1.8).passed


def test_at_most_boundary() -> None:
    assert at_most("c", "err", 0.05, 0.05).passed
    assert at_most("c", "err", 1e-9, 0.05).passed
    assert not at_most("c", "err", 0.0501, 0.05).passed


def test_expected_text_and_fields() -> None:
    check = at_least("poiseuille", "order", 1.95, 1.8, detail="L2 velocity")
    assert check == Check("poiseuille", "order", 1.95, ">= 1.8", True, "L2 velocity")
    assert at_most("c", "err", 0.01, 0.05).expected == "<= 0.05"


def test_numpy_scalar_measured() -> None:
    check = at_least("c", "order", np.float64(2.0), 1.8)
    assert check.passed and isinstance(check.measured, float)


@pytest.mark.parametrize("ctor", [at_least, at_most])
@pytest.mark.parametrize("missing", [math.nan, None, np.nan])
def test_missing_never_passes(ctor, missing) -> None:
    check = ctor("c", "x", missing, 1.0, detail="extra")
    assert not check.passed
    assert math.isnan(check.measured)
    assert ("None" in check.detail) if missing is None else ("NaN" in check.detail)
    assert "extra" in check.detail


@pytest.mark.parametrize("ctor", [at_least, at_most])
def test_nan_fails_even_against_nan_or_infinite_bound(ctor) -> None:
    for bound in (math.nan, math.inf, -math.inf):
        assert not ctor("c", "x", math.nan, bound).passed


def test_failed() -> None:
    check = failed("dam_break", "run", "solver exited with code 139")
    assert not check.passed
    assert math.isnan(check.measured)
    assert check.expected == "run completes"
    assert check.detail == "solver exited with code 139"


def test_check_is_frozen() -> None:
    with pytest.raises(dataclasses.FrozenInstanceError):
        at_least("c", "x", 1.0, 0.0).passed = False  # type: ignore[misc]
