"""Constants and checks shared by several test modules, so that no test module imports another
(tests/test_style.py checks that). Fixtures shared the same way are in tests/conftest.py.

The test modules import this one as ``from helpers import ...``: pytest puts the folder of a test
module that is not in a package (tests/ has no ``__init__.py``) on ``sys.path``, wherever pytest
is started from and in every xdist worker.

Reference values and tolerances: the acceptance criteria of a plain direct solution against the
indirect one (docs/method.md, section 10): shooting residual < 1e-9; direct and indirect flight
times within 1e-4 relative at the default mesh; |H - 1| <= 1e-8 along the extremal (H(tf) = 1
normalisation and H constant for an autonomous system); lambda_theta = 0 (free final polar angle,
Eqs. (22) and (25) of Mengali, Quarta & Janhunen 2008). Across a thrust switch Hermite-Simpson
converges at first order (docs/method.md, section 7), so the collocation error of tf on N nodes is
estimated as 2 |tf(N) - tf(2N - 1)|.
"""

from __future__ import annotations

import itertools

import numpy as np

from esail_ocp import solve
from esail_ocp.options import SolveOptions

RESIDUAL_MAX = 1e-9
REL_TF_MAX = 1e-4
H_ERROR_MAX = 1e-8
LAMBDA_THETA_MAX = 1e-12

#: The design grid: >= 12 cases over a0 in [0.2, 6] mm/s^2, alpha_max in [20, 35] deg, Mars and Venus.
DESIGN_GRID = list(itertools.product(["mars", "venus"], [0.2, 1.0, 6.0], [20.0, 35.0])) + [
    ("mars", 3.0, 27.5),
    ("venus", 3.0, 27.5),
]
#: The points of DESIGN_GRID that tests/test_refine.py::test_design_grid_refined_meets_indirect
#: refines: it solves them directly and indirectly for its own check anyway, and runs
#: check_design_point on those same two solves, so tests/test_indirect.py does not solve them a
#: second time; it checks the rest of DESIGN_GRID.
REFINED_IN_TEST_REFINE = DESIGN_GRID[:12]

#: The near-Earth-asteroid figures, tested beside their study (tests/test_nea.py) and counted among
#: every figure by tests/test_figures.py.
NEA_FIGURES = ("mqa2012-fig17", "mqa2012-fig18", "mqa2012-table2")


def check_extremal(direct, indirect):
    """The indirect solution is an extremal that meets the acceptance criteria against ``direct``."""
    assert indirect.status == "optimal", indirect.attempts
    assert indirect.residual < RESIDUAL_MAX
    assert abs(indirect.tf_days - direct.tf_days) / direct.tf_days <= REL_TF_MAX
    assert indirect.max_hamiltonian_error <= H_ERROR_MAX
    assert indirect.max_abs_lambda_theta <= LAMBDA_THETA_MAX
    assert np.all(np.isfinite(indirect.to_dataframe().drop(columns="alpha_deg")))


def check_design_point(mission, sail, direct, indirect):
    """The design grid's checks of a direct solution and the indirect one seeded from it."""
    check_extremal(direct, indirect)
    # The indirect tf is below the direct one, or above it by no more than the collocation error.
    finer = solve(mission, sail, SolveOptions(nodes=2 * direct.nodes - 1))
    collocation_error = 2.0 * abs(direct.tf_days - finer.tf_days)
    assert indirect.tf_days <= direct.tf_days + collocation_error
