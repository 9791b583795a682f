"""Property-based tests (hypothesis) of the public API and the command line.

Bad and extreme inputs must end in a ValueError naming the parameter, an explicit failed or
unreachable status, or a finite answer: never a NaN in a result marked successful, never a hang
(every solve has an iteration limit), never a traceback at the command line. The examples are
derandomised, so CI sees the same cases every run.
"""

from __future__ import annotations

import contextlib
import io
import json
import math

import numpy as np
import pytest

from esail_ocp.options import RefineOptions, SolveOptions

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from esail_ocp import DistanceMission, EscapeMission, ParkingOrbit, Rendezvous, ResonanceMission, Sail, solve  # noqa: E402
from esail_ocp.analytic import radial  # noqa: E402
from esail_ocp.cli import main  # noqa: E402

FAST = settings(derandomize=True, deadline=None, max_examples=150)
SOLVES = settings(derandomize=True, deadline=None, max_examples=8)

# any float, including NaN, infinities, zero, subnormals and huge values
anything = st.floats(allow_nan=True, allow_infinity=True)
plausible = st.floats(min_value=1e-3, max_value=1e3)


def _run_cli(argv: list) -> tuple[int, io.StringIO, io.StringIO]:
    """Run the esail-ocp command in-process: (exit status, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(argv)
        except SystemExit as exc:  # argparse's own usage errors
            code = exc.code
    return code, out, err


def _names(exc: ValueError, *names: str) -> bool:
    return any(n in str(exc) for n in names)


@FAST
@given(a0=anything, alpha=anything, kappa=anything)
def test_sail_is_valid_or_refused(a0, alpha, kappa):
    try:
        sail = Sail(a0_mm_s2=a0, alpha_max_deg=alpha, kappa=kappa)
    except ValueError as exc:
        assert _names(exc, "a0_mm_s2", "alpha_max_deg", "kappa")
        return
    assert all(math.isfinite(v) for v in (sail.a0, sail.alpha_max, sail.kappa))
    assert sail.a0 > 0 and 0 <= sail.alpha_max < math.pi / 2


def _check_radial(result):
    d = result.to_dict()
    if result.reachable:
        assert math.isfinite(result.beta_min) and result.beta_min > 0
        if result.case == "asymptotic":  # the sail must thrust for ever (kappa > 1): no jettison
            assert result.jettison_au is None and not result.attained
        else:
            assert result.jettison_au is not None and math.isfinite(result.jettison_au) and result.jettison_au > 0
        for key in ("beta_star", "target_energy", "powered_days", "coast_days"):
            assert d[key] is None or math.isfinite(d[key])
    else:
        assert result.beta_min is None and result.jettison_au is None and "unreachable" in result.reason


@FAST
@given(R=anything, kappa=st.one_of(anything, st.floats(min_value=0.05, max_value=3.0)), a=st.one_of(anything, plausible))
def test_distance_analysis_is_finite_or_refused(R, kappa, a):
    try:
        result = radial.distance(R, ParkingOrbit(a_au=a), kappa=kappa)
    except ValueError as exc:
        assert _names(exc, "distance_au", "kappa", "a_au")
        return
    _check_radial(result)


@FAST
@given(
    ratio=st.one_of(anything, st.text(max_size=8), st.from_regex(r"\A-?[0-9]{1,3}:-?[0-9]{1,3}\Z")),
    kappa=st.floats(min_value=0.05, max_value=3.0),
)
def test_resonance_analysis_is_finite_or_refused(ratio, kappa):
    try:
        result = radial.resonance(ratio, kappa=kappa)
    except ValueError as exc:
        assert _names(exc, "ratio")
        return
    _check_radial(result)


@FAST
@given(e0=anything, theta0=anything, v_inf=anything, kappa=st.floats(min_value=0.05, max_value=3.0))
def test_escape_analysis_is_finite_or_refused(e0, theta0, v_inf, kappa):
    try:
        result = radial.escape(ParkingOrbit(1.0, e0, theta0), kappa=kappa, v_inf_km_s=v_inf)
    except ValueError as exc:
        assert _names(exc, "e0", "theta0_deg", "v_inf_km_s")
        return
    _check_radial(result)
    assert result.tangency.beta_star > 0


numbers = st.one_of(
    st.sampled_from(["nan", "inf", "-inf", "0", "-1", "1e308", "1e-308", "abc", ""]),
    st.floats(allow_nan=False, allow_infinity=False, width=32).map(repr),
)


@settings(derandomize=True, deadline=None, max_examples=80)
@given(
    command=st.sampled_from(["escape", "distance", "resonance"]),
    kappa=numbers,
    a=numbers,
    e0=numbers,
    theta0=numbers,
    target=numbers,
)
def test_cli_radial_never_tracebacks(command, kappa, a, e0, theta0, target):
    argv = [command, "--kappa", kappa, "--a-au", a, "--e0", e0, "--theta0-deg", theta0, "--json"]
    if command == "distance":
        argv += ["--distance-au", target]
    elif command == "resonance":
        argv += ["--ratio", target]
    else:
        argv += ["--v-inf-km-s", target]
    code, out, err = _run_cli(argv)
    assert code in (0, 1, 2), (argv, code)
    if code == 2:
        assert err.getvalue().count("\n") == 1 and "Traceback" not in err.getvalue()
    else:
        json.loads(out.getvalue(), parse_constant=lambda c: pytest.fail(f"non-finite {c} in the JSON of {argv}"))


def _finite_if_optimal(solution):
    if solution.success:
        assert solution.tf_days is not None and math.isfinite(solution.tf_days) and solution.tf_days > 0
        assert np.all(np.isfinite(solution.x)) and np.all(np.isfinite(solution.u))
        assert math.isfinite(solution.verification.final_state_error)
    else:
        assert solution.tf_days is None and solution.message


RENDEZVOUS_CASES = dict(
    a0=st.floats(min_value=0.3, max_value=6.0),
    alpha=st.floats(min_value=5.0, max_value=60.0),
    kappa=st.floats(min_value=0.5, max_value=2.0),
    rf=st.floats(min_value=0.5, max_value=3.0),
)


def _rendezvous_case(a0, alpha, kappa, rf, max_iter=500):
    if abs(rf - 1.0) < 0.05:
        rf += 0.1
    _finite_if_optimal(
        solve(Rendezvous(rf_au=rf), Sail(a0, alpha, kappa=kappa), SolveOptions(ipopt_options={"max_iter": max_iter}))
    )


def _rendezvous_case_capped(a0, alpha, kappa, rf):
    _rendezvous_case(a0, alpha, kappa, rf, max_iter=5)


# The small variant: 3 derandomised examples with at most 5 IPOPT iterations per try (a case that
# fails then fails sooner, through the same retries; the three fail with 20 iterations too, and the
# first, 0.3 mm/s^2 to 0.5 AU on 862 nodes, took a quarter of a minute with 20); the slow one: 8
# examples, 500 iterations.
test_rendezvous_solve_is_finite_or_failed = settings(SOLVES, max_examples=3)(given(**RENDEZVOUS_CASES)(_rendezvous_case_capped))
test_rendezvous_solve_is_finite_or_failed_more_cases = pytest.mark.slow(SOLVES(given(**RENDEZVOUS_CASES)(_rendezvous_case)))


@SOLVES
@given(
    kind=st.sampled_from(["escape", "distance", "resonance"]),
    a0=st.floats(min_value=0.5, max_value=5.0),
    alpha=st.sampled_from([0.0, 10.0, 30.0]),
    target=st.floats(min_value=0.4, max_value=6.0),
)
def test_parking_orbit_solve_is_finite_failed_or_unreachable(kind, a0, alpha, target):
    if kind == "escape":
        mission = EscapeMission()
    elif kind == "distance":
        mission = DistanceMission(target if abs(target - 1.0) > 0.05 else 1.2)
    else:
        mission = ResonanceMission(target if abs(target - 1.0) > 0.05 else 1.2)
    solution = solve(mission, Sail(a0, alpha), SolveOptions(ipopt_options={"max_iter": 500}))
    if solution.status == "unreachable":
        assert "unreachable" in solution.hint and solution.tf_days is None
    else:
        _finite_if_optimal(solution)


@settings(derandomize=True, deadline=None, max_examples=25)
@given(a0=numbers, alpha=numbers, rf=numbers, kappa=numbers)
def test_cli_rendezvous_never_tracebacks(a0, alpha, rf, kappa):
    argv = [
        "rendezvous",
        "--rf-au",
        rf,
        "--a0-mm-s2",
        a0,
        "--alpha-max-deg",
        alpha,
        "--kappa",
        kappa,
        "--max-iter",
        "100",
        "--json",
    ]
    code, out, err = _run_cli(argv)
    assert code in (0, 1, 2), (argv, code)
    assert "Traceback" not in err.getvalue()
    if code != 2:
        report = json.loads(out.getvalue(), parse_constant=lambda c: pytest.fail(f"non-finite {c} in the JSON of {argv}"))
        assert (report["status"] == "optimal") == (code == 0)


REFINE_CASES = dict(
    a0=st.floats(min_value=0.3, max_value=6.0),
    alpha=st.floats(min_value=10.0, max_value=50.0),
    rf=st.floats(min_value=0.6, max_value=2.5),
    tolerance=st.floats(min_value=1e-11, max_value=1e-5),
)


def _refinement_case(a0, alpha, rf, tolerance):
    """A refined solution marked optimal is finite, meets its tolerance and stays near the plain one."""
    if abs(rf - 1.0) < 0.05:
        rf += 0.1
    solution = solve(
        Rendezvous(rf_au=rf),
        Sail(a0, alpha),
        SolveOptions(ipopt_options={"max_iter": 500}, refine=RefineOptions(tolerance=tolerance)),
    )
    _finite_if_optimal(solution)
    if solution.success and hasattr(solution, "plain"):
        assert solution.max_local_error <= tolerance
        # the plain solve's first-order switch error is far below 1e-3 on these meshes
        assert abs(solution.tf_days - solution.plain.tf_days) <= 1e-3 * solution.plain.tf_days
        assert json.dumps(solution.to_dict(), allow_nan=False)


# The small variant: 3 derandomised examples; the slow one: 5.
test_refinement_is_finite_or_failed = settings(derandomize=True, deadline=None, max_examples=3)(
    given(**REFINE_CASES)(_refinement_case)
)
test_refinement_is_finite_or_failed_more_cases = pytest.mark.slow(
    settings(derandomize=True, deadline=None, max_examples=5)(given(**REFINE_CASES)(_refinement_case))
)


@settings(derandomize=True, deadline=None, max_examples=40)
@given(tolerance=st.one_of(numbers, st.just("1e-9")), refine=st.booleans())
def test_cli_refine_flags_never_traceback(tolerance, refine):
    argv = ["rendezvous", "--target", "venus", "--tolerance", tolerance, "--max-iter", "1", "--json"] + (
        ["--refine"] if refine else []
    )
    code, out, err = _run_cli(argv)
    assert code in (1, 2), (argv, code)  # max_iter 1 cannot converge; bad tolerances are refused
    assert "Traceback" not in err.getvalue()
    if not refine:
        assert code == 2 and "--tolerance" in err.getvalue()
