"""Direct transcriptions, selected by name or by class through :func:`get_transcription`."""

from __future__ import annotations

from .base import Samples, Transcription, check_mesh, uniform_mesh
from .hermite_simpson import HermiteSimpson

#: Registry: method name -> transcription class.
TRANSCRIPTIONS: dict[str, type[Transcription]] = {HermiteSimpson.name: HermiteSimpson}


def get_transcription(method: str | type[Transcription]) -> type[Transcription]:
    """The transcription class registered as ``method``, or ``method`` itself when it is a
    :class:`Transcription` subclass (as scipy's ``solve_ivp`` takes a method by name or class)."""
    if isinstance(method, type) and issubclass(method, Transcription):
        return method
    try:
        return TRANSCRIPTIONS[method]
    except (KeyError, TypeError):
        raise ValueError(
            f"method = {method!r} is not known: must be one of {sorted(TRANSCRIPTIONS)} or a Transcription subclass"
        ) from None


__all__ = ["Samples", "Transcription", "HermiteSimpson", "TRANSCRIPTIONS", "get_transcription", "check_mesh", "uniform_mesh"]
