"""Bad input raises ValueError naming the parameter, its value and the valid range."""

from __future__ import annotations

import math

import numpy as np
import pytest

from esail_ocp import Guess, Rendezvous, Sail, solve
from esail_ocp.options import SolveOptions


@pytest.mark.parametrize(
    "kwargs, name, fragment",
    [
        (dict(a0_mm_s2=0.0, alpha_max_deg=20), "a0_mm_s2", "> 0"),
        (dict(a0_mm_s2=-0.5, alpha_max_deg=20), "a0_mm_s2", "-0.5"),
        (dict(a0_mm_s2=math.nan, alpha_max_deg=20), "a0_mm_s2", "finite and > 0"),
        (dict(a0_mm_s2=math.inf, alpha_max_deg=20), "a0_mm_s2", "finite and > 0"),
        (dict(a0_mm_s2="0.5", alpha_max_deg=20), "a0_mm_s2", "real number > 0"),
        (dict(a0_mm_s2=0.5, alpha_max_deg=90), "alpha_max_deg", "[0, 90)"),
        (dict(a0_mm_s2=0.5, alpha_max_deg=-1), "alpha_max_deg", "[0, 90)"),
        (dict(a0_mm_s2=0.5, alpha_max_deg=math.nan), "alpha_max_deg", "finite and in [0, 90)"),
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
        (dict(rf_au=math.nan), "rf_au", "finite and > 0"),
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
        solve(Rendezvous.to_target("mars"), Sail(0.5, 20), SolveOptions(nodes=nodes))


def test_unknown_method():
    with pytest.raises(ValueError, match="method = 'euler'.*hermite-simpson"):
        solve(Rendezvous.to_target("mars"), Sail(0.5, 20), SolveOptions(method="euler"))


def test_rendezvous_needs_steering():
    # Radial thrust only conserves the angular momentum (Mengali et al. 2008, Eq. (17) with
    # alpha = 0), so no circle-to-circle transfer exists.
    with pytest.raises(ValueError, match="alpha_max_deg = 0.0 .* must be > 0"):
        solve(Rendezvous.to_target("mars"), Sail(0.5, 0.0))


def test_thrust_law_without_usable_thrust():
    with pytest.raises(ValueError, match="kappa = 1e\\+308"):
        solve(Rendezvous.to_target("mars"), Sail(0.5, 20.0, kappa=1e308))


def _guess():
    return Rendezvous.to_target("mars").initial_guess(Sail(0.5, 20.0))


@pytest.mark.parametrize(
    "change, fragment",
    [
        (lambda g: dict(tf=-g.tf), "guess.tf"),
        (lambda g: dict(tf=math.nan), "guess.tf"),
        (lambda g: dict(x=g.x * np.nan), "NaN"),
        (lambda g: dict(u=g.u[:, :-1]), "shapes"),
        (lambda g: dict(s=g.s[::-1]), "increase"),
    ],
)
def test_bad_guess(change, fragment):
    g = _guess()
    fields = dict(tf=g.tf, s=g.s, x=g.x, u=g.u)
    fields.update(change(g))
    with pytest.raises(ValueError, match=fragment):
        Guess(**fields)


def test_failed_solution_without_trajectory_is_no_guess():
    not_attempted = solve(Rendezvous(rf_au=0.3), Sail(0.05, 5))
    with pytest.raises(ValueError, match="no trajectory"):
        solve(Rendezvous.to_target("mars"), Sail(0.5, 20), guess=not_attempted)


def test_bad_ipopt_option():
    with pytest.raises(ValueError, match="ipopt_options"):
        solve(Rendezvous.to_target("mars"), Sail(0.5, 20), SolveOptions(ipopt_options={"max_iter": -3}))
