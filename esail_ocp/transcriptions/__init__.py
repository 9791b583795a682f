"""Direct transcriptions, selected by name through :data:`TRANSCRIPTIONS`."""

from .base import Samples, Transcription
from .hermite_simpson import HermiteSimpson

#: Registry: method name -> transcription class.
TRANSCRIPTIONS: dict[str, type[Transcription]] = {HermiteSimpson.name: HermiteSimpson}


def get_transcription(method: str) -> type[Transcription]:
    """Return the transcription class registered as ``method``."""
    try:
        return TRANSCRIPTIONS[method]
    except KeyError:
        raise ValueError(f"method = {method!r} is not known: must be one of {sorted(TRANSCRIPTIONS)}") from None


__all__ = ["Samples", "Transcription", "HermiteSimpson", "TRANSCRIPTIONS", "get_transcription"]
