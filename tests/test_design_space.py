"""The default guess over the design space below (slow: run with ``-m slow``).

a0 in [0.05, 6] mm/s^2, alpha_max in [5, 60] deg, r_f in [0.3, 5] AU: every case either converges
or fails with a message that names what to change. No reference values here: the checks are
convergence and the physics of the answer (a feasible transfer, flight time falling with a0).
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from esail_ocp import Rendezvous, Sail, solve

A0 = [0.05, 0.5, 6.0]
ALPHA = [5.0, 20.0, 60.0]
RF = [0.3, 0.723332, 1.52368, 5.0]


# Always-run sample of the sweep below: the box's extremes that solve in about a second each.
FAST_CORNERS = [(6.0, 5.0, 5.0), (6.0, 60.0, 0.3), (0.05, 60.0, 1.52368), (0.5, 5.0, 0.723332), (1.0, 20.0, 5.0)]


@pytest.mark.parametrize("a0, alpha_max, rf", FAST_CORNERS)
def test_default_guess_converges_at_corners(a0, alpha_max, rf):
    sol = solve(Rendezvous(rf_au=rf), Sail(a0, alpha_max))
    assert sol.status == "optimal", sol.hint
    assert abs(sol.x[0, -1] - rf) < 1e-8 and abs(sol.x[2, -1]) < 1e-8


@pytest.mark.slow
@pytest.mark.parametrize("alpha_max, rf", list(itertools.product(ALPHA, RF)))
def test_default_guess_over_design_space(alpha_max, rf):
    times = []
    for a0 in A0:
        sol = solve(Rendezvous(rf_au=rf), Sail(a0, alpha_max))
        if sol.status == "optimal":
            assert abs(sol.x[0, -1] - rf) < 1e-8 and abs(sol.x[2, -1]) < 1e-8
            times.append(sol.tf_days)
        else:
            # what to change: a stronger sail, and an explicit mesh where one within MAX_NODES would do
            assert sol.message == "Not_Attempted" and "a0_mm_s2" in sol.hint, sol.hint
            assert ("nodes=" in sol.hint) != ("MAX_NODES" in sol.hint), sol.hint
            times.append(np.inf)
    assert times[-1] < np.inf  # the strongest sail always converges
    assert times == sorted(times, reverse=True)  # more thrust, shorter flight
