"""The command line, ``esail-ocp`` (:mod:`esail_ocp.cli.main`), with the radial-mission
(:mod:`esail_ocp.cli.radial`), NEA (:mod:`esail_ocp.cli.nea`) and refinement
(:mod:`esail_ocp.cli.refine`) commands in their own modules."""

from esail_ocp.cli.main import main

__all__ = ["main"]
