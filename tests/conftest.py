"""Shared fixtures: the paper's two cases are solved once per test session."""

from __future__ import annotations

import os

os.environ.setdefault("MPLBACKEND", "Agg")  # end-to-end tests draw figures; no screen here

import pytest

from esail_ocp import Rendezvous, Sail, solve

PAPER_SAIL = dict(a0_mm_s2=0.5, alpha_max_deg=20.0)


@pytest.fixture(scope="session")
def mars_solution():
    return solve(Rendezvous.to_target("mars"), Sail(**PAPER_SAIL))


@pytest.fixture(scope="session")
def venus_solution():
    return solve(Rendezvous.to_target("venus"), Sail(**PAPER_SAIL))
