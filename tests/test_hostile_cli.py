"""Hostile input at the command line, generated: every refusal is exit 2, one line naming the flag,
before any solve.

Each case takes a valid command, replaces the values of one or two of its flags by values the
flag cannot take (negative, zero, NaN, infinite, absurdly large, not a number, a date outside the
ephemeris...) and runs ``esail-ocp`` in this process. The expectations:

- exit status 2, never a traceback, never 0 or 1;
- one line on stderr, naming one of the flags that was given a bad value;
- no direct solve started (the IPOPT entry point is replaced by one that raises) and no
  catalogue read: a refusal comes before any work;
- within a per-case time limit (a hang is a failure).

The default profile draws :data:`DEFAULT_EXAMPLES` cases, seeded (derandomised), in a few
seconds; ``-m slow`` draws :data:`SLOW_EXAMPLES`.
"""

from __future__ import annotations

import contextlib
import io

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from esail_ocp.cli.main import main

DEFAULT_EXAMPLES = 150
SLOW_EXAMPLES = 2000
#: A refusal takes milliseconds in this process; 2 s is a hang.
DEADLINE_MS = 2000

NOT_A_NUMBER = ["x", "", "1,5", "--", "0x"]
NEGATIVE_OR_ZERO = ["-1", "0", "-0", "nan", "inf", "-inf", "1e400"] + NOT_A_NUMBER
ANGLE = ["-1", "91", "100", "1e9", "nan", "inf"] + NOT_A_NUMBER
COUNT = ["0", "-1", "10000000", "1.5", "nan"] + NOT_A_NUMBER
ACCELERATION = ["-1", "0", "nan", "inf", "1e308"] + NOT_A_NUMBER
DATE = ["2051-06-01", "1799-12-31", "2030-13-01", "2030-02-30", "tomorrow", ""]

#: command -> (a valid argv, {flag: values it cannot take}). Each flag's value is a single token;
#: a flag of several values (--to-elements) has whole bad tuples.
COMMANDS = {
    "rendezvous": (
        ["rendezvous", "--target", "mars"],
        {
            "--a0-mm-s2": ACCELERATION,
            "--alpha-max-deg": ANGLE,
            "--kappa": ["nan", "inf", "-1", "0"] + NOT_A_NUMBER,
            "--nodes": COUNT,
            "--max-iter": COUNT[:2] + NOT_A_NUMBER,
            "--r0-au": NEGATIVE_OR_ZERO + ["1e-9"],
            "--indirect-max-iterations": ["0", "-1"] + NOT_A_NUMBER,
        },
    ),
    "rendezvous-rf": (
        ["rendezvous", "--rf-au", "1.5"],
        {"--rf-au": NEGATIVE_OR_ZERO + ["1e-9", "1"], "--a0-mm-s2": ACCELERATION},
    ),
    "transfer": (
        ["transfer", "--to", "mars", "--a0-mm-s2", "1"],
        {
            "--a0-mm-s2": ACCELERATION,
            "--alpha-max-deg": ANGLE,
            "--nodes": COUNT,
            "--longitudes-deg": ["nan", "inf"] + NOT_A_NUMBER,
            "--to-elements": [
                ("1.5", "0.9999", "1", "0", "0"),  # perihelion inside the Sun
                ("-1", "0.1", "1", "0", "0"),
                ("1.5", "1.5", "1", "0", "0"),
                ("1.5", "-0.1", "1", "0", "0"),
                ("1.5", "0.1", "nan", "0", "0"),
                ("1.5", "0.1", "1", "inf", "0"),
            ],
        },
    ),
    "transfer-dated": (
        ["transfer", "--to", "mars", "--a0-mm-s2", "1", "--depart", "2030-01-01"],
        {
            "--depart": DATE,
            "--a0-mm-s2": ACCELERATION,
            "--window-days": NEGATIVE_OR_ZERO + ["1e9"],
            "--launch-v-inf-km-s": ["-1", "nan", "inf", "1e9"] + NOT_A_NUMBER,
            "--arrive": DATE + ["2029-01-01"],
        },
    ),
    "transfer-scan": (
        ["transfer", "--to", "mars", "--a0-mm-s2", "1", "--depart", "2030-01-01", "--window-days", "100", "--scan"],
        {"--scan-step-days": NEGATIVE_OR_ZERO, "--window-days": NEGATIVE_OR_ZERO},
    ),
    "escape": (
        ["escape"],
        {
            "--a0-mm-s2": ACCELERATION,
            "--e0": ["-0.1", "1", "1.5", "0.9999", "nan"] + NOT_A_NUMBER,
            "--a-au": NEGATIVE_OR_ZERO + ["1e-9"],
            "--kappa": ["nan", "inf", "-1"] + NOT_A_NUMBER,
            "--v-inf-km-s": ["-1", "nan", "inf"] + NOT_A_NUMBER,
            "--max-powered-days": ["100"],  # without --direct: it would do nothing
        },
    ),
    "sweep": (
        ["sweep", "--backend", "serial", "--target", "mars", "--a0-mm-s2", "1"],  # the tripwires are in this process
        {
            "--a0-mm-s2": ACCELERATION,
            "--alpha-max-deg": ANGLE,
            "--kappa": ["nan", "inf", "-1"] + NOT_A_NUMBER,
            "--workers": COUNT[:2] + NOT_A_NUMBER,
        },
    ),
    "nea": (
        ["nea", "--q", "1"],
        {
            "--q": NEGATIVE_OR_ZERO,
            "--a0-max-mm-s2": ACCELERATION[:3] + NOT_A_NUMBER,  # 1e308 is a threshold that counts every body
            "--kappa": ["nan", "inf", "-1"] + NOT_A_NUMBER,
        },
    ),
    "design": (
        ["design", "--wire-radius-um", "10"],
        {
            "--wire-radius-um": NEGATIVE_OR_ZERO,
            "--tethers": COUNT[:2] + NOT_A_NUMBER,
            "--n-cm3": NEGATIVE_OR_ZERO,
            "--te-ev": NEGATIVE_OR_ZERO,
            "--v-sw-km-s": NEGATIVE_OR_ZERO,
            "--payload-fraction": ["1", "-0.1", "nan", "2"] + NOT_A_NUMBER,
        },
    ),
}


class WorkStarted(Exception):
    """Raised where a solve or a catalogue read would start: the input got past the boundary."""


@pytest.fixture(scope="module", autouse=True)
def imported():
    """What any command may import, imported before the first timed case: a case's deadline is
    for its refusal, not for loading the solver once per process."""
    import esail_ocp.direct  # noqa: F401
    import esail_ocp.studies.sweep  # noqa: F401


@pytest.fixture(autouse=True)
def no_work(monkeypatch):
    """Replace the direct solver's IPOPT run and the catalogue reader by tripwires."""
    from esail_ocp.data import catalogues
    from esail_ocp.direct import core

    def tripwire(*args, **kwargs):
        raise WorkStarted

    monkeypatch.setattr(core.Problem, "solve", tripwire)
    monkeypatch.setattr(catalogues, "read_catalogue", tripwire)


def _argv(base: list[str], bad: dict) -> list[str]:
    argv = list(base)
    for flag, value in bad.items():
        if flag in argv:  # replace the base's own value of this flag
            k = argv.index(flag)
            del argv[k : k + 2]
        argv += [flag, *value] if isinstance(value, tuple) else [f"{flag}={value}"]
    return argv


@st.composite
def hostile(draw):
    name = draw(st.sampled_from(sorted(COMMANDS)))
    base, flags = COMMANDS[name]
    chosen = draw(st.lists(st.sampled_from(sorted(flags)), min_size=1, max_size=2, unique=True))
    bad = {flag: draw(st.sampled_from(flags[flag])) for flag in chosen}
    return _argv(base, bad), chosen


def run(argv: list[str]) -> tuple[int, str]:
    """(exit status, stderr) of ``esail-ocp argv`` in this process."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            status = main(argv)
        except SystemExit as exc:  # argparse's refusals
            status = exc.code
    return status, err.getvalue()


def check(argv: list[str], flags: list[str]) -> None:
    try:
        status, stderr = run(argv)
    except WorkStarted:
        pytest.fail(f"esail-ocp {' '.join(argv)}: a solve or a catalogue read started before the input was refused")
    lines = [line for line in stderr.splitlines() if line.strip()]
    assert status == 2, f"esail-ocp {' '.join(argv)}: exit {status}, stderr {stderr!r}"
    assert len(lines) == 1, f"esail-ocp {' '.join(argv)}: {len(lines)} lines on stderr: {stderr!r}"
    assert "Traceback" not in stderr
    assert any(flag in lines[0] for flag in flags), f"esail-ocp {' '.join(argv)}: names none of {flags}: {lines[0]!r}"


def test_the_tripwires_fire():
    """The harness can fail: a valid command reaches the solver, and the tripwire says so."""
    with pytest.raises(WorkStarted):
        run(["rendezvous", "--target", "mars"])
    check(["rendezvous", "--target", "mars", "--a0-mm-s2", "-1"], ["--a0-mm-s2"])


def profile(examples: int):
    """The harness's hypothesis settings: seeded, ``examples`` cases, each within the deadline."""
    return settings(
        max_examples=examples,
        deadline=DEADLINE_MS,
        derandomize=True,
        suppress_health_check=[HealthCheck.function_scoped_fixture],
    )


@profile(DEFAULT_EXAMPLES)
@given(hostile())
def test_hostile_arguments_are_refused_at_the_boundary(case):
    check(*case)


@pytest.mark.slow
@profile(SLOW_EXAMPLES)
@given(hostile())
def test_hostile_arguments_are_refused_at_the_boundary_long(case):
    check(*case)
