"""The package as researchers receive it: its licence, its citation, its one version, its wheel.

The quick tests build the wheel from a copy of the tree (no network: the build back-end already
installed) and read what it holds; the slow one builds it with ``python -m build`` as a release
would, installs it alone into a fresh venv outside the repository and runs two commands there.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
import venv
import zipfile
from pathlib import Path

import jsonschema
import pytest
import tomllib
import yaml

import esail_ocp

ROOT = Path(__file__).resolve().parents[1]
#: The Citation File Format 1.2.0 schema (citation-file-format.github.io/1.2.0/schema.json, CC-BY-4.0),
#: as shipped by cffconvert 2.0.0; tests/data/README.md says where it came from.
CFF_SCHEMA = ROOT / "tests" / "data" / "citation_cff_1.2.0.schema.json"
#: What the wheel must hold besides the code: the catalogues, their licence notice and provenance.
WHEEL_DATA = (
    "esail_ocp/data/gtoc5_ast_ephem.txt",
    "esail_ocp/data/gtoc5_ast_ephem.LICENSE",
    "esail_ocp/data/mpc_nea_extended.json.gz",
    "esail_ocp/data/README.md",
)


def test_citation_cff_is_valid():
    """CITATION.cff validates against the CFF 1.2.0 schema, and its version is the package's."""
    citation = yaml.safe_load((ROOT / "CITATION.cff").read_text(encoding="utf-8"))
    schema = json.loads(CFF_SCHEMA.read_text(encoding="utf-8"))
    validator = jsonschema.Draft7Validator(schema, format_checker=jsonschema.Draft7Validator.FORMAT_CHECKER)
    validator.validate(citation)  # raises on any violation, formats (dates, URIs) included
    assert citation["version"] == esail_ocp.__version__
    assert citation["license"] == "MIT"


def test_citation_cff_schema_rejects_a_broken_file():
    """The validation can fail: a citation without authors is refused by the same schema."""
    citation = yaml.safe_load((ROOT / "CITATION.cff").read_text(encoding="utf-8"))
    del citation["authors"]
    schema = json.loads(CFF_SCHEMA.read_text(encoding="utf-8"))
    with pytest.raises(jsonschema.ValidationError, match="authors"):
        jsonschema.Draft7Validator(schema).validate(citation)


def test_the_version_is_set_in_one_place():
    """The version is written only in esail_ocp/_version.py: the build reads it from there, and
    no other file of the package or of its metadata spells it out (CITATION.cff's copy is checked
    above)."""
    pyproject = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    assert "version" not in pyproject["project"]
    assert "version" in pyproject["project"]["dynamic"]
    assert pyproject["tool"]["setuptools"]["dynamic"]["version"] == {"attr": "esail_ocp._version.__version__"}
    pattern = re.compile(r"""(?:__version__|version|release)\s*=\s*["']\d+\.\d+""")
    spelled = [
        str(p.relative_to(ROOT))
        for p in [*ROOT.glob("esail_ocp/**/*.py"), ROOT / "docs" / "conf.py", ROOT / "pyproject.toml"]
        if pattern.search(p.read_text(encoding="utf-8"))
    ]
    assert spelled == ["esail_ocp/_version.py"]


def test_license_is_mit_and_shipped():
    text = (ROOT / "LICENSE").read_text(encoding="utf-8")
    assert text.startswith("MIT License")
    pyproject = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    assert pyproject["project"]["license"] == "MIT"  # an SPDX expression (PEP 639)
    assert pyproject["project"]["license-files"] == ["LICENSE"]


def _wheel_from_copy(src: Path, tmp_path: Path) -> Path:
    """Build the wheel offline from a copy of the tree, with the build back-end already installed."""
    out = tmp_path / "wheels"
    cmd = [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(out), str(src)]
    subprocess.run(cmd, check=True, capture_output=True, text=True, timeout=300)
    (wheel,) = out.glob("esail_ocp-*.whl")
    return wheel


def test_wheel_holds_the_catalogues_the_notices_and_the_licence(tracked_tree, tmp_path):
    wheel = _wheel_from_copy(tracked_tree, tmp_path)
    assert wheel.name.startswith(f"esail_ocp-{esail_ocp.__version__}-py3-none-any")
    with zipfile.ZipFile(wheel) as zf:
        names = set(zf.namelist())
        metadata = zf.read(f"esail_ocp-{esail_ocp.__version__}.dist-info/METADATA").decode()
        entry_points = zf.read(f"esail_ocp-{esail_ocp.__version__}.dist-info/entry_points.txt").decode()
    for path in WHEEL_DATA:
        assert path in names, path
    assert any(n.endswith(".dist-info/licenses/LICENSE") or n.endswith(".dist-info/LICENSE") for n in names)
    assert not any(n.startswith(("tests/", "benchmarks/", "problems/", "docs/")) for n in names)
    assert f"Version: {esail_ocp.__version__}" in metadata
    assert "esail-ocp = esail_ocp.cli:main" in entry_points


@pytest.mark.slow
def test_wheel_installs_alone_and_runs(tracked_tree, tmp_path):
    """``python -m build`` as a release would (isolated, from PyPI: the sdist, then the wheel from
    it), the wheel installed alone into a fresh venv outside the repository, and run from a folder
    outside it: ``esail-ocp demo`` and ``esail-ocp nea --catalogue mpc`` (the catalogues come from
    the wheel, not the tree)."""
    src = tracked_tree
    subprocess.run([sys.executable, "-m", "build", "--outdir", str(tmp_path / "dist"), str(src)], check=True, timeout=900)
    (wheel,) = (tmp_path / "dist").glob("esail_ocp-*.whl")
    shutil.rmtree(src)  # nothing of the tree is left to fall back on
    env_dir = tmp_path / "venv"
    venv.create(env_dir, with_pip=True)
    bin_dir = env_dir / ("Scripts" if sys.platform == "win32" else "bin")
    subprocess.run([str(bin_dir / "python"), "-m", "pip", "install", "-q", str(wheel)], check=True, timeout=900)
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    located = subprocess.run(
        [str(bin_dir / "python"), "-c", "import esail_ocp; print(esail_ocp.__file__)"],
        cwd=run_dir, check=True, capture_output=True, text=True,
    )  # fmt: skip
    assert Path(located.stdout.strip()).is_relative_to(env_dir)
    demo = subprocess.run([str(bin_dir / "esail-ocp"), "demo"], cwd=run_dir, capture_output=True, text=True, timeout=1200)
    assert demo.returncode == 0, demo.stdout + demo.stderr
    assert (run_dir / "earth_mars_rendezvous.png").stat().st_size > 0
    nea = subprocess.run(
        [str(bin_dir / "esail-ocp"), "nea", "--catalogue", "mpc"], cwd=run_dir, capture_output=True, text=True, timeout=600
    )
    assert nea.returncode == 0, nea.stdout + nea.stderr
    assert "40871" in nea.stdout  # esail_ocp/data/README.md: 40871 NEAs in the shipped MPC file
