"""Benchmark: how fast the command line answers before any solve (``--help``, a refused input).

A refusal of bad input should come at once: the command line should import what a command needs
when it needs it. Each case runs in a new process, ``--repeats`` times. The cases are ``python -c
pass`` (the interpreter alone, the floor), ``import esail_ocp``, ``esail-ocp --help`` and
``esail-ocp rendezvous --rf-au -1`` (refused: exit 2). Without ``--quick`` the same cases also run
for ``--previous`` (a commit checked out in a git worktree), alternately with this tree, so that
the machine's load falls on both alike. It prints medians and their ratios: to the interpreter
alone, and this tree's over the previous commit's. The last line is one JSON object.

Target: a refusal within 0.3 s on the project's 2-core machine.

    python benchmarks/bench_cli.py                  # 7 repeats, against the previous commit
    python benchmarks/bench_cli.py --quick          # 2 repeats, this tree only, for the test suite
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _previous_main import compare_with_previous  # noqa: E402 -- the benchmarks' shared helper

ROOT = Path(__file__).resolve().parents[1]
#: main before the command line was made to answer at once.
BEFORE = "485a27d"
#: Target for a refused input, seconds.
TARGET_REFUSAL_S = 0.3
#: name -> (python arguments, expected exit status).
CASES = {
    "interpreter": (["-c", "pass"], 0),
    "import": (["-c", "import esail_ocp"], 0),
    "help": (["-m", "esail_ocp.cli", "--help"], 0),
    "refusal": (["-m", "esail_ocp.cli", "rendezvous", "--rf-au", "-1"], 2),
}


def run_case(name: str, tree: Path) -> float:
    """Seconds of one new process running case ``name`` against the package in ``tree``."""
    arguments, expected = CASES[name]
    env = {**os.environ, "PYTHONPATH": str(tree)}
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, *arguments], capture_output=True, text=True, env=env, cwd=tree)
    elapsed = time.perf_counter() - t0
    if proc.returncode != expected:
        raise RuntimeError(f"{name}: exit {proc.returncode}, expected {expected}: {proc.stderr.strip()[-300:]}")
    return elapsed


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--quick", action="store_true", help="2 repeats, no previous commit, for the test suite")
    parser.add_argument("--previous", default=BEFORE, help="the commit to compare with (default %(default)s)")
    args = parser.parse_args(argv)
    repeats = 2 if args.quick else args.repeats
    times = {name: [] for name in CASES}
    for _ in range(repeats):
        for name in CASES:  # the cases in turn, round after round
            times[name].append(run_case(name, ROOT))
    medians = {name: statistics.median(values) for name, values in times.items()}
    floor = medians["interpreter"]
    print(f"esail-ocp before any solve, medians of {repeats} new processes:")
    for name, value in medians.items():
        print(f"  {name:12s} {value:6.3f} s   {value / floor:5.1f} x the interpreter alone")
    result = {
        "repeats": repeats,
        **{f"{name}_s": value for name, value in medians.items()},
        "refusal_over_interpreter": medians["refusal"] / floor,
        "meets_refusal_target": medians["refusal"] <= TARGET_REFUSAL_S,
        "previous": None,
    }
    print(f"  refusal target: <= {TARGET_REFUSAL_S} s: {'met' if result['meets_refusal_target'] else 'NOT met'}")
    if not args.quick:
        for name in ("help", "refusal"):
            print(f"  {name}, this tree against {args.previous}:")
            previous = compare_with_previous(args.previous, repeats, lambda tree, _scratch, n=name: run_case(n, tree))
            if previous is not None:
                result[f"{name}_speedup_vs_previous"] = previous["speedup_vs_previous_main"]
                result["previous"] = previous["previous_main"]
    print(json.dumps(result))
    return result


if __name__ == "__main__":
    main()
