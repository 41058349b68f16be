"""Shared building blocks of the scenario models.

Every numeric field states its unit (``json_schema_extra={"unit": ...}``) and its meaning
(``description``), so that the JSON Schema and the UI can show both.
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, Field


class SpecModel(BaseModel):
    """Base of all scenario models: frozen, and unknown keys are errors."""

    model_config = ConfigDict(frozen=True, extra="forbid", populate_by_name=True)


def quantity(default: Any = ..., *, unit: str, description: str, **constraints: Any) -> Any:
    """A numeric field with its unit and description recorded in the JSON Schema."""
    return Field(default, description=description, json_schema_extra={"unit": unit}, **constraints)


def text(default: Any = ..., *, description: str, **kw: Any) -> Any:
    """A non-numeric field with its description."""
    return Field(default, description=description, **kw)


def require_increasing(values: list[float], name: str) -> None:
    """Raise ``name: must be strictly increasing`` unless values are."""
    if any(b <= a for a, b in zip(values, values[1:], strict=False)):
        raise ValueError(f"{name}: must be strictly increasing")


def require_length(values: list | None, n: int, name: str, like: str) -> None:
    """Raise ``name: must have n entries like <like>`` unless len(values) == n (or None)."""
    if values is not None and len(values) != n:
        raise ValueError(f"{name}: must have {n} entries like {like}")
