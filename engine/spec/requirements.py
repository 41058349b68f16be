"""Requirements section of a scenario: named expressions checked on runs and campaigns.

The expression language is described in ``engine.requirements.parser``; an expression is parsed
when the scenario is validated (syntax, units and functions), never evaluated by Python.
"""

from __future__ import annotations

from pydantic import field_validator

from .base import SpecModel, quantity, text

MAX_EXPRESSION_CHARS = 500


class Requirement(SpecModel):
    """A requirement: an expression over summary quantities and a required probability."""

    name: str = text(description="Unique requirement name", min_length=1, max_length=100)
    expression: str = text(
        description="Such as 'max(q) <= 45 kPa' or 'abs(injection.inclination_deg - 97.4) < 0.05'",
        max_length=MAX_EXPRESSION_CHARS)
    probability: float = quantity(
        0.99, unit="1", description="Required probability of success over a campaign", gt=0, le=1)
    description: str = text("", description="Free text, such as the source of the requirement")

    @field_validator("expression")
    @classmethod
    def _parses(cls, v: str) -> str:
        from engine.requirements.parser import RequirementSyntaxError, parse

        try:
            parse(v)
        except RequirementSyntaxError as err:
            raise ValueError(str(err)) from None
        return v


def check_unique(requirements: list[Requirement]) -> None:
    names = [r.name for r in requirements]
    for i, n in enumerate(names):
        if n in names[:i]:
            raise ValueError(f"requirements[{i}].name: duplicate name {n!r}")
