"""The module paths of esail_ocp 0.x before the package was split into subpackages.

``import esail_ocp.thrust`` (and ``from esail_ocp import thrust``, ``from esail_ocp.refine import
refine``) keeps working: a finder on ``sys.meta_path`` answers each old name with the module that
now holds its code, the same module object, with a ``DeprecationWarning`` naming the new path.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.machinery
import sys
import warnings

#: Old module name -> the module that holds its code now.
MOVED = {
    "esail_ocp.physics": "esail_ocp.models.physics",
    "esail_ocp.thrust": "esail_ocp.models.esail",
    "esail_ocp.solar_sail": "esail_ocp.models.solar_sail",
    "esail_ocp.dynamics": "esail_ocp.models.polar",
    "esail_ocp.radial": "esail_ocp.analytic.radial",
    "esail_ocp.catalogues": "esail_ocp.data.catalogues",
    "esail_ocp.core": "esail_ocp.direct.core",
    "esail_ocp.refine": "esail_ocp.direct.refine",
    "esail_ocp.radial_direct": "esail_ocp.direct.radial",
    "esail_ocp.pmp": "esail_ocp.indirect.pmp",
    "esail_ocp.verify": "esail_ocp.verification.resimulation",
    "esail_ocp.sweep": "esail_ocp.studies.sweep",
    "esail_ocp.families": "esail_ocp.studies.families",
    "esail_ocp.figures": "esail_ocp.studies.figures",
    "esail_ocp.figures_nea": "esail_ocp.studies.figures_nea",
    "esail_ocp.nea": "esail_ocp.studies.nea",
    "esail_ocp.propulsion": "esail_ocp.studies.propulsion",
    "esail_ocp.cli_radial": "esail_ocp.cli.radial",
    "esail_ocp.cli_nea": "esail_ocp.cli.nea",
    "esail_ocp.cli_refine": "esail_ocp.cli.refine",
}


class _Alias(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Finds an old module name and loads it as the module that replaced it."""

    def __init__(self) -> None:
        self._specs: dict[str, importlib.machinery.ModuleSpec] = {}

    def find_spec(self, fullname, path=None, target=None):
        if fullname not in MOVED:
            return None
        return importlib.machinery.ModuleSpec(fullname, self)

    def create_module(self, spec):
        new = MOVED[spec.name]
        # stacklevel: past importlib's frames to the user's import statement, as near as it can be
        warnings.warn(f"{spec.name} has moved to {new}; import it from there", DeprecationWarning, stacklevel=2)
        module = importlib.import_module(new)
        self._specs[spec.name] = module.__spec__
        return module

    def exec_module(self, module):
        """Nothing to run (the module is the new one, imported); give it back its own spec, which
        the import system has just replaced by the alias's."""
        module.__spec__ = self._specs.pop(module.__spec__.name, module.__spec__)


def install() -> None:
    """Put the finder on ``sys.meta_path`` (once), and register ``esail_ocp.compare``.

    ``esail_ocp.compare`` is also the name of the function :func:`esail_ocp.compare`; loading a
    module under that name would make the import system overwrite the function with it. So the
    old module path is entered in ``sys.modules`` directly (``import esail_ocp.compare`` and
    ``from esail_ocp.compare import compare`` keep working, without a warning), and the package's
    attribute stays the function. Old paths are for imports; ``python -m`` takes the new ones.
    """
    if not any(isinstance(f, _Alias) for f in sys.meta_path):
        sys.meta_path.append(_Alias())
    sys.modules.setdefault("esail_ocp.compare", importlib.import_module("esail_ocp.verification.comparison"))
