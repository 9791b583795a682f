"""The package's shape, measured by an ``ast`` walk and held by bounds: long parameter lists,
attribute probes in the solvers, module length, and the maps of the package (docs/architecture.md
and the import-linter contracts) naming every module.

``python tests/test_structure.py`` prints the figures (the table of the package's shape).
"""

from __future__ import annotations

import ast
import re
import sys
from pathlib import Path

import tomllib

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "esail_ocp"

#: The solvers: where a probe (``hasattr``, ``getattr`` with a default) stands for a contract
#: the object should state (esail_ocp.contracts).
SOLVERS = ("direct", "indirect", "verification")
#: No module longer than this many lines: a longer one holds two concerns.
MAX_MODULE_LINES = 700
#: Parameters a function may take (self and cls not counted).
MAX_PARAMETERS = 6
#: Functions allowed more than MAX_PARAMETERS parameters, at most three, each with why (besides
#: dataclass constructors, which this walk does not see: their parameters are their fields).
PARAMETER_EXEMPTIONS = {
    # Janhunen & Sandroos 2007, Eq. (8): the force per length in the plasma's own quantities (density,
    # speed, electron temperature, as arrays along the distance), the tether's voltage and radius, K and r0.
    "esail_ocp.models.physics:force_per_length_n_m": "a physical formula in its own quantities",
    # Janhunen & Sandroos 2007, section 6: the wire budget at a voltage, of the wire's density, the
    # gun's power per mass and Eq. (8)'s own options.
    "esail_ocp.models.mass_budget:wire_budget": "a physical formula in its own quantities",
}


def modules() -> list[Path]:
    """Every module of the package."""
    return sorted(PACKAGE.rglob("*.py"))


def module_name(path: Path) -> str:
    """The dotted name of a module file (a package's ``__init__.py``: the package)."""
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _parameters(node: ast.FunctionDef | ast.AsyncFunctionDef) -> int:
    a = node.args
    return len([x for x in a.posonlyargs + a.args + a.kwonlyargs if x.arg not in ("self", "cls")])


def long_parameter_lists() -> list[tuple[str, int]]:
    """(``module:function``, parameters) of every function taking more than MAX_PARAMETERS."""
    found = []
    for path in modules():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and _parameters(node) > MAX_PARAMETERS:
                found.append((f"{module_name(path)}:{node.name}", _parameters(node)))
    return found


def _in_solvers(path: Path) -> bool:
    parts = path.relative_to(PACKAGE).parts
    return parts[0] in SOLVERS or parts == ("solution.py",)


def probes() -> list[str]:
    """``module:line`` of every ``hasattr(...)`` and three-argument ``getattr(...)`` in the solvers and solution.py."""
    found = []
    for path in filter(_in_solvers, modules()):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
                if node.func.id == "hasattr" or (node.func.id == "getattr" and len(node.args) == 3):
                    found.append(f"{module_name(path)}:{node.lineno}")
    return found


def module_lines() -> dict[str, int]:
    """Lines of every module."""
    return {module_name(p): p.read_text().count("\n") for p in modules()}


def test_no_function_takes_more_than_six_parameters_but_the_exempted():
    found = dict(long_parameter_lists())
    assert len(PARAMETER_EXEMPTIONS) <= 3
    unexempted = {name: n for name, n in found.items() if name not in PARAMETER_EXEMPTIONS}
    assert not unexempted, unexempted


def test_the_solvers_ask_contracts_instead_of_probing_attributes():
    found = probes()
    assert not found, found


def test_no_module_is_longer_than_the_bound():
    lines = module_lines()
    long = {name: n for name, n in lines.items() if n > MAX_MODULE_LINES}
    assert not long, long


def test_the_architecture_page_lists_every_module():
    """docs/architecture.md's tree names every module file of the package by its file name (a
    package's ``__init__.py`` by its folder's line)."""
    page = (ROOT / "docs" / "architecture.md").read_text()
    files = [p for p in modules() if p.name != "__init__.py"]
    missing = [str(p.relative_to(ROOT)) for p in files if not re.search(rf"(?<![\w.]){re.escape(p.name)}\b", page)]
    assert not missing, f"docs/architecture.md does not list: {missing}"


def _contract_names(contract: dict) -> set[str]:
    """The modules a contract names, as dotted names (a container's layers prefixed by it)."""
    names = set()
    for entry in contract.get("layers", []) + contract.get("source_modules", []):
        for name in re.split(r"[|:]", entry):
            name = name.strip()
            for container in contract.get("containers", [""]):
                names.add(f"{container}.{name}" if container else name)
    return names


def test_the_import_contracts_name_every_module():
    """Every module of the package is named by an import-linter contract: a top layer for a
    top-level module or subpackage, and a container's layer for each module inside one."""
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())
    named = set().union(*(_contract_names(c) for c in config["tool"]["importlinter"]["contracts"]))
    unnamed = [module_name(p) for p in modules() if module_name(p) not in named | {"esail_ocp"}]
    assert not unnamed, f"no import-linter contract names: {unnamed}"


def test_the_top_level_names_every_plotting_function():
    """esail_ocp's lazy table repeats esail_ocp.plotting.__all__ (reading it would import
    matplotlib with the package): the two lists must stay one."""
    import esail_ocp
    import esail_ocp.plotting as plotting

    lazy = {name for name, module in esail_ocp._LAZY.items() if module == "esail_ocp.plotting"}
    assert lazy == set(plotting.__all__), lazy ^ set(plotting.__all__)


def test_the_counts_can_fail(tmp_path, monkeypatch):
    """The walks find what they look for: a made-up module with a probe and a long parameter list."""
    made = tmp_path / "esail_ocp" / "direct"
    made.mkdir(parents=True)
    (made / "made.py").write_text("def f(a, b, c, d, e, f, g):\n    return hasattr(a, 'x')\n")
    monkeypatch.setattr(sys.modules[__name__], "ROOT", tmp_path)
    monkeypatch.setattr(sys.modules[__name__], "PACKAGE", tmp_path / "esail_ocp")
    assert long_parameter_lists() == [("esail_ocp.direct.made:f", 7)]
    assert probes() == ["esail_ocp.direct.made:2"]


if __name__ == "__main__":
    lines = module_lines()
    largest = max(lines, key=lines.get)
    print("| measure | now | bound (test) |")
    print("|---|---|---|")
    print(
        f"| functions with more than {MAX_PARAMETERS} parameters | {len(long_parameter_lists())} | "
        f"only the {len(PARAMETER_EXEMPTIONS)} exempted (test_no_function_takes_more_than_six_parameters_but_the_exempted) |"
    )
    print(
        f"| attribute probes in {', '.join(SOLVERS)}, solution.py | {len(probes())} | "
        "0 (test_the_solvers_ask_contracts_instead_of_probing_attributes) |"
    )
    print(
        f"| largest module | {largest} ({lines[largest]} lines) | <= {MAX_MODULE_LINES} (test_no_module_is_longer_than_the_bound) |"
    )
    if "-v" in sys.argv:
        for name, n in long_parameter_lists():
            print(f"  {n:3d}  {name}")
        for where in probes():
            print(f"  probe  {where}")
