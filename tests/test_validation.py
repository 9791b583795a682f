"""Bad input raises ValueError naming the parameter, its value and the valid range."""

from __future__ import annotations

import math

import pytest

from esail_ocp import Rendezvous, Sail, solve


@pytest.mark.parametrize(
    "kwargs, name, fragment",
    [
        (dict(a0_mm_s2=0.0, alpha_max_deg=20), "a0_mm_s2", "> 0"),
        (dict(a0_mm_s2=-0.5, alpha_max_deg=20), "a0_mm_s2", "-0.5"),
        (dict(a0_mm_s2=math.nan, alpha_max_deg=20), "a0_mm_s2", "finite"),
        (dict(a0_mm_s2=math.inf, alpha_max_deg=20), "a0_mm_s2", "finite"),
        (dict(a0_mm_s2="0.5", alpha_max_deg=20), "a0_mm_s2", "real number"),
        (dict(a0_mm_s2=0.5, alpha_max_deg=90), "alpha_max_deg", "[0, 90)"),
        (dict(a0_mm_s2=0.5, alpha_max_deg=-1), "alpha_max_deg", "[0, 90)"),
        (dict(a0_mm_s2=0.5, alpha_max_deg=math.nan), "alpha_max_deg", "finite"),
        (dict(a0_mm_s2=0.5, alpha_max_deg=20, kappa=0.0), "kappa", "> 0"),
        (dict(a0_mm_s2=0.5, alpha_max_deg=20, kappa=-1.0), "kappa", "> 0"),
    ],
)
def test_sail_rejects_bad_input(kwargs, name, fragment):
    with pytest.raises(ValueError) as err:
        Sail(**kwargs)
    assert name in str(err.value) and fragment in str(err.value)


@pytest.mark.parametrize(
    "kwargs, name, fragment",
    [
        (dict(rf_au=0.0), "rf_au", "> 0"),
        (dict(rf_au=-1.5), "rf_au", "> 0"),
        (dict(rf_au=math.nan), "rf_au", "finite"),
        (dict(rf_au=1.0), "rf_au", "differ from r0_au"),
        (dict(rf_au=1.5, r0_au=0.0), "r0_au", "> 0"),
        (dict(rf_au=2.0, r0_au=2.0), "rf_au", "differ from r0_au"),
    ],
)
def test_rendezvous_rejects_bad_input(kwargs, name, fragment):
    with pytest.raises(ValueError) as err:
        Rendezvous(**kwargs)
    assert name in str(err.value) and fragment in str(err.value)


def test_unknown_target():
    with pytest.raises(ValueError, match="target = 'jupiter'.*mars.*venus"):
        Rendezvous.to_target("jupiter")


@pytest.mark.parametrize("nodes", [0, 5, 10, 50.5, True])
def test_too_few_nodes(nodes):
    with pytest.raises(ValueError, match="nodes"):
        solve(Rendezvous.to_target("mars"), Sail(0.5, 20), nodes=nodes)


def test_unknown_method():
    with pytest.raises(ValueError, match="method = 'euler'.*hermite-simpson"):
        solve(Rendezvous.to_target("mars"), Sail(0.5, 20), method="euler")
