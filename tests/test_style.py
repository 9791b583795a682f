"""The code's shape is checked like its answers: ruff's lint and format check (rules and line
length in pyproject.toml) and import-linter's contracts (the layers of the flow, no import cycle,
matplotlib only in the plotting module) run in every default test run."""

from __future__ import annotations

import ast
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CODE = ["esail_ocp", "tests", "benchmarks", "problems"]


def _run(*command: str) -> subprocess.CompletedProcess:
    return subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=300)


def test_ruff_lint():
    proc = _run(sys.executable, "-m", "ruff", "check", *CODE)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_ruff_format():
    proc = _run(sys.executable, "-m", "ruff", "format", "--check", *CODE)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_import_contracts():
    lint_imports = shutil.which("lint-imports", path=str(Path(sys.executable).parent)) or shutil.which("lint-imports")
    assert lint_imports, "import-linter is part of the test extra: pip install -e '.[test]'"
    proc = _run(lint_imports)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "0 broken" in proc.stdout


def test_no_import_cycle():
    """No module of the package imports, directly or through others, a module that imports it
    (imports inside functions count: grimp reads them all)."""
    import grimp

    graph = grimp.build_graph("esail_ocp")
    cycles = []
    for module in sorted(graph.modules):
        for imported in graph.find_modules_directly_imported_by(module):
            if imported != "esail_ocp" and graph.chain_exists(importer=imported, imported=module):
                cycles.append(f"{module} <-> {imported}")
    assert not cycles, cycles


def _modules_imported(tree: ast.AST) -> set[str]:
    """The names an import statement of a module's code mentions, at any depth (inside functions
    too): the parts of a dotted module path and the names imported from it (``import a.b``: a and
    b; ``from a import b``: a and b; ``from . import b``: b)."""
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            names = [node.module or ""] + [alias.name for alias in node.names]
        else:
            continue
        found |= {part for name in names for part in name.split(".") if part}
    return found


def test_no_test_module_imports_another():
    """Shared fixtures are in tests/conftest.py, shared constants and checks in tests/helpers.py:
    a test module may then be renamed, moved or run alone without breaking another."""
    paths = sorted((ROOT / "tests").glob("*.py"))
    test_modules = {path.stem for path in paths if path.stem.startswith("test_")}
    offenders = []
    for path in paths:
        imported = _modules_imported(ast.parse(path.read_text(encoding="utf-8"), filename=str(path)))
        offenders += [f"tests/{path.name} imports {name}" for name in sorted(imported & test_modules - {path.stem})]
    assert not offenders, "; ".join(offenders)


IMPORT_PLOTTING = """
import matplotlib
matplotlib.use("svg")
import matplotlib.pyplot as plt
fig = plt.figure()
import esail_ocp.plotting as plotting
plotting.check_figure_path("path", "figure.png")
assert matplotlib.get_backend().lower() == "svg", matplotlib.get_backend()
assert plt.fignum_exists(fig.number), "the user's figure was closed"
print("ok")
"""


def test_importing_plotting_keeps_the_users_backend_and_figures(tmp_path):
    proc = subprocess.run([sys.executable, "-c", IMPORT_PLOTTING], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0 and proc.stdout.strip() == "ok", proc.stdout + proc.stderr
