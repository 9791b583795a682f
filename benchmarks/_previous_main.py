"""What the benchmarks share: timing this tree against the previous main in a git worktree.

The previous main is the commit before the phase-core redesign; it is checked out in a temporary
git worktree and both trees are run alternately, each in new processes, so that the machine's
load falls on both alike. Only the ratio of their medians is a result.
"""

from __future__ import annotations

import statistics
import subprocess
import tempfile
from pathlib import Path
from typing import Callable

ROOT = Path(__file__).resolve().parents[1]
#: The main branch before the phase-core redesign.
PREVIOUS_MAIN = "e5f0261"


def compare_with_previous(revision: str, repeats: int, run: Callable[[Path, Path], float]) -> dict | None:
    """``run(tree, scratch)`` -> seconds for ``revision`` and for this tree, alternately.

    ``scratch`` is an empty directory of the run's own (for a solver cache). Returns the keys the
    benchmarks' JSON carries, or None when ``revision`` cannot be checked out (not a git checkout).
    """
    try:
        commit = subprocess.run(
            ["git", "-C", str(ROOT), "rev-parse", revision], capture_output=True, text=True, check=True
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        print(f"  previous main {revision!r} not found (not a git checkout?): comparison skipped")
        return None
    times = {"previous": [], "current": []}
    with tempfile.TemporaryDirectory() as folder:
        tree = Path(folder) / "previous"
        subprocess.run(
            ["git", "-C", str(ROOT), "worktree", "add", "--detach", str(tree), commit], capture_output=True, check=True
        )
        try:
            for k in range(repeats):
                for name, path in (("previous", tree), ("current", ROOT)):
                    scratch = Path(folder) / f"scratch-{name}-{k}"
                    scratch.mkdir()
                    times[name].append(run(path, scratch))
        finally:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(tree)], capture_output=True)
    previous, current = statistics.median(times["previous"]), statistics.median(times["current"])
    print(f"  previous main {commit}: {previous:.3f} s; this tree: {current:.3f} s; speed-up {previous / current:.2f}x")
    return {
        "speedup_vs_previous_main": previous / current,
        "previous_main": commit,
        "previous_main_s": previous,
        "current_new_process_s": current,
    }
