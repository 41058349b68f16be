"""Transcriptions of an OCP into an NLP: Radau collocation and multiple shooting."""

from .base import NLP, PhaseSolution, Transcription
from .collocation import RadauCollocation
from .shooting import MultipleShooting


def make(method: str, **options) -> Transcription:
    """A transcription by name: 'collocation' (Radau) or 'multiple_shooting'."""
    if method == "collocation":
        return RadauCollocation(**options)
    if method == "multiple_shooting":
        return MultipleShooting(**options)
    raise ValueError(f"unknown transcription {method!r}")


__all__ = ["NLP", "MultipleShooting", "PhaseSolution", "RadauCollocation", "Transcription", "make"]
