"""Names of a package imported from their modules on first use (PEP 562).

A package's ``__init__`` re-exports the public names of its modules. Importing them all at once
would load CasADi, SciPy and pandas for a command that only refuses a bad flag, so a package
lists where each name lives and :func:`attach` gives it the module ``__getattr__`` and
``__dir__`` that import a name's module the first time the name is asked for.
"""

from __future__ import annotations

import importlib
from typing import Callable, Mapping


def attach(package: str, names: Mapping[str, str]) -> tuple[Callable[[str], object], Callable[[], list[str]]]:
    """The ``__getattr__`` and ``__dir__`` of ``package`` for ``names`` (name -> defining module).

    Parameters
    ----------
    package : str
        The package's ``__name__``.
    names : mapping of str to str
        Each public name and the module that defines it.

    Returns
    -------
    (callable, callable)
        ``__getattr__`` (imports the name's module, keeps the value in the package, returns it;
        ``AttributeError`` for any other name) and ``__dir__``.

    Examples
    --------
    >>> __getattr__, __dir__ = attach("mypackage", {"sqrt": "math"})  # doctest: +SKIP
    """
    namespace = importlib.import_module(package).__dict__

    def __getattr__(name: str):
        if name not in names:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(names[name]), name)
        namespace[name] = value  # asked once: a plain attribute from then on
        return value

    def __dir__() -> list[str]:
        return sorted(set(namespace) | set(names))

    return __getattr__, __dir__
