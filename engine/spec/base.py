"""Shared building blocks of the scenario models.

Every numeric field states its unit (``json_schema_extra={"unit": ...}``) and its meaning
(``description``), so that the JSON Schema and the UI can show both.

Numbers are strict: a string ("343") or a boolean (true) where a number is expected is an
error at the field's path, not a number (an integer stays a number for a float field: JSON
has one number type). Numbers are finite (NaN and infinity are refused, with the field
path), and a physical quantity has a sane largest magnitude by unit (``MAX_MAGNITUDE``): a dry mass of 1e308 kg or an
Isp of 1e308 s is an input error, not a flight. The bounds are far beyond any launcher (the
heaviest flown stack is about 5e6 kg with 7.6e7 N of thrust), so they only catch runaway input.
"""

from __future__ import annotations

from typing import Any

from pydantic import AfterValidator, BaseModel, ConfigDict, Field, ValidationInfo

MAX_MAGNITUDE = {
    "kg": 1e8, "N": 1e9, "s": 1e6, "m": 1e9, "m/s": 1e5, "m/s^2": 1e4, "m^2": 1e4,
    "Pa": 1e10, "N*m": 1e12, "kg*m": 1e10, "kg*m^2": 1e12, "Hz": 1e6, "K": 1e5,
    "kg/m^3": 1e5,
}
# bounds by field name: beyond 1e4 s no engine is a rocket engine (ion thrusters reach a few
# thousand seconds); a planet may be far larger than a trajectory, as the reference cases' flat
# planet (1e5 Earth radii, uniform gravity to 3e-7 over 100 km) is
MAX_BY_NAME = {"isp_vac_s": 1e4, "equatorial_radius_m": 1e13}


def _limit(name: str, extra: Any) -> float | None:
    """The largest magnitude of field ``name`` with ``json_schema_extra`` ``extra``."""
    if not isinstance(extra, dict) or extra.get("unit") not in MAX_MAGNITUDE:
        return None
    return MAX_BY_NAME.get(name, MAX_MAGNITUDE[extra["unit"]])


class SpecModel(BaseModel):
    """Base of all scenario models: frozen, unknown keys are errors, values are strict (no
    string or boolean taken for a number, no number for a boolean), numbers are finite (a
    quantity of a physical unit is bounded too, see ``quantity``)."""

    model_config = ConfigDict(frozen=True, extra="forbid", populate_by_name=True,
                              allow_inf_nan=False, strict=True)

    @classmethod
    def __get_pydantic_json_schema__(cls, core_schema: Any, handler: Any) -> dict[str, Any]:
        """The model's schema with each bounded quantity's ``maximum`` (and ``minimum``)."""
        schema = handler(core_schema)
        props = handler.resolve_ref_schema(schema).get("properties", {})
        for name, field in cls.model_fields.items():
            limit = _limit(name, field.json_schema_extra)
            if limit is not None and (field.alias or name) in props:
                _schema_bound(props[field.alias or name], limit)
        return schema


def _largest(value: Any) -> float:
    """The largest magnitude among the numbers of ``value`` (nested lists), 0 for none."""
    if value is None or isinstance(value, bool):
        return 0.0
    if isinstance(value, int | float):
        return abs(value)
    if isinstance(value, list | tuple):
        try:
            return max(map(abs, value), default=0.0)  # a flat list, in one C loop
        except TypeError:
            return max((_largest(v) for v in value), default=0.0)
    return 0.0


def _schema_bound(schema: dict[str, Any], limit: float) -> None:
    """Write ``maximum`` (and ``minimum`` where the field sets none) on each number of a
    field's schema, inside arrays and optional values too."""
    if schema.get("type") in ("number", "integer"):
        schema.setdefault("maximum", limit)
        if "minimum" not in schema and "exclusiveMinimum" not in schema:
            schema["minimum"] = -limit
    for sub in schema.get("anyOf", []):
        _schema_bound(sub, limit)
    if isinstance(schema.get("items"), dict):
        _schema_bound(schema["items"], limit)


def quantity(default: Any = ..., *, unit: str, description: str, **constraints: Any) -> Any:
    """A numeric field with its unit and description recorded in the JSON Schema. A physical
    unit's field also gets the check of its largest magnitude (one call for the field, only
    for bounded fields: a validator on every field doubled the validation time)."""
    field = Field(default, description=description, json_schema_extra={"unit": unit},
                  **constraints)
    if unit in MAX_MAGNITUDE:
        def check(value: Any, info: ValidationInfo) -> Any:
            limit = MAX_BY_NAME.get(info.field_name, MAX_MAGNITUDE[unit])
            if _largest(value) > limit:
                raise ValueError(f"must be at most {limit:g} {unit} in magnitude")
            return value

        field.metadata.append(AfterValidator(check))
    return field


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
