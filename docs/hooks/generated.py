"""MkDocs hook: the pages generated from the code at build time.

- ``reference/scenario.md``: the scenario reference, one table per model of the JSON Schema
  that ``engine.spec.json_schema()`` gives (the same document as ``ascent schema`` and
  ``GET /api/v1/schema``), with units, defaults and bounds; and the schema itself as
  ``reference/scenario.schema.json``.
- ``reference/python.md``: the API reference of the ``engine`` facade, one mkdocstrings block
  per entry of ``engine.__all__`` at the path it resolves to, so a module that moves behind the
  facade moves here too, and of ``engine.spec``.

The pages are built in memory (``File.generated``); nothing is written into ``docs/``.
"""

from __future__ import annotations

import json
from typing import Any

from mkdocs.structure.files import File, Files

BOUNDS = (
    ("minimum", ">= {}"),
    ("exclusiveMinimum", "> {}"),
    ("maximum", "<= {}"),
    ("exclusiveMaximum", "< {}"),
    ("minItems", "at least {} items"),
    ("maxItems", "at most {} items"),
)


def on_files(files: Files, config: Any) -> Files:
    from engine.spec import json_schema

    schema = json_schema()
    generated = {
        "reference/scenario.md": scenario_page(schema),
        "reference/scenario.schema.json": json.dumps(schema, indent=2) + "\n",
        "reference/python.md": python_page(),
    }
    for path, content in generated.items():
        files.append(File.generated(config, path, content=content))
    return files


# -- the scenario reference -----------------------------------------------------------------


def scenario_page(schema: dict[str, Any]) -> str:
    defs = schema.get("$defs", {})
    lines = [
        "# Scenario schema",
        "",
        "Generated at build time from the scenario models (`engine.spec`), the document that",
        "`ascent schema` prints and `GET /api/v1/schema` serves",
        "([download it](scenario.schema.json)). Every number carries its unit; SI throughout,",
        "angles in degrees (fields ending in `_deg`). A field without a default is required.",
        "Unknown fields are refused.",
        "",
    ]
    lines += model_section("Scenario", schema)
    for name in sorted(defs):
        lines += model_section(name, defs[name])
    return "\n".join(lines) + "\n"


def model_section(name: str, model: dict[str, Any]) -> list[str]:
    out = [f"## {name} {{#{anchor(name)}}}", ""]
    if model.get("description"):
        out += [one_line(model["description"]), ""]
    props = model.get("properties")
    if not props:
        kind = type_of(model)
        return out + [f"Type: {kind}.", ""]
    required = set(model.get("required", []))
    out += ["| field | type | unit | default | bounds | description |",
            "| --- | --- | --- | --- | --- | --- |"]
    for field, spec in props.items():
        default = "required" if field in required else default_of(spec)
        out.append("| " + " | ".join([
            f"`{field}`", type_of(spec), cell(unit_of(spec)), default, bounds_of(spec),
            cell(one_line(spec.get("description", ""))),
        ]) + " |")
    return out + [""]


def anchor(name: str) -> str:
    return "schema-" + name.lower()


def type_of(spec: dict[str, Any]) -> str:
    if "$ref" in spec:
        ref = spec["$ref"].rsplit("/", 1)[-1]
        return f"[{ref}](#{anchor(ref)})"
    if "const" in spec:
        return f"`{json.dumps(spec['const'])}`"
    if "enum" in spec:
        return " \\| ".join(f"`{json.dumps(v)}`" for v in spec["enum"])
    for key in ("anyOf", "oneOf"):
        if key in spec:
            kinds = [type_of(s) for s in spec[key] if s.get("type") != "null"]
            nullable = any(s.get("type") == "null" for s in spec[key])
            return " or ".join(kinds) + (" or null" if nullable else "")
    kind = spec.get("type", "any")
    if kind == "array":
        items = spec.get("items")
        return f"list of {type_of(items)}" if items else "list"
    if kind == "object" and isinstance(spec.get("additionalProperties"), dict):
        return f"map of {type_of(spec['additionalProperties'])}"
    return kind


def unit_of(spec: dict[str, Any]) -> str:
    for s in [spec, *spec.get("anyOf", []), spec.get("items") or {}]:
        if s.get("unit"):
            return str(s["unit"])
    return ""


def default_of(spec: dict[str, Any]) -> str:
    if "default" not in spec:
        return ""
    text = json.dumps(spec["default"])
    return f"`{text}`" if len(text) <= 30 else "(see schema)"


def bounds_of(spec: dict[str, Any]) -> str:
    found = []
    for s in [spec, *spec.get("anyOf", []), spec.get("items") or {}]:
        found += [fmt.format(number(s[k])) for k, fmt in BOUNDS if k in s]
    return cell(", ".join(dict.fromkeys(found)))


def number(value: Any) -> str:
    """1e+09 for 1000000000.0, 1 for 1.0: bounds read as a person writes them."""
    return f"{value:g}" if isinstance(value, float) else str(value)


def one_line(text: str) -> str:
    return " ".join(str(text).split())


def cell(text: str) -> str:
    """Table-safe: pipes escaped, and brackets too (``C_N[mach][alpha]`` is no link)."""
    return text.replace("|", "\\|").replace("[", "\\[").replace("]", "\\]")


# -- the Python API reference ---------------------------------------------------------------


def facade_entries() -> list[tuple[str, str]]:
    """(name, dotted path of its definition) of every entry of ``engine.__all__``, found by
    resolving it (so the page follows the facade however it loads its entries); the scenario
    models are left to the ``engine.spec`` section."""
    import engine
    import engine.spec

    entries = []
    for name in engine.__all__:
        if name.startswith("__") or name in engine.spec.__all__:
            continue
        obj = getattr(engine, name)
        entries.append((name, f"{obj.__module__}.{obj.__qualname__}"))
    return entries


def python_page() -> str:

    lines = [
        "# Python API",
        "",
        "Generated at build time from the docstrings. `import engine` is cheap: its entry points",
        "load on first use. Import them from `engine` (and the scenario models from",
        "`engine.spec`); the modules behind them may move.",
        "",
        "```python",
        "import engine",
        'scn = engine.load_scenario("examples/small_launcher_2stage.json")',
        "res = engine.simulate(scn)",
        'res.summary["injection"]',
        'df = res.to_pandas()          # units in df.attrs["units"]',
        "```",
        "",
        "## The `engine` facade",
        "",
    ]
    for name, path in facade_entries():
        lines += [f"::: {path}", "    options:", f"      heading: engine.{name}", ""]
    lines += [
        "## Scenario models: `engine.spec`",
        "",
        "::: engine.spec",
        "    options:",
        "      show_root_heading: false",
        "      members: [load_scenario, scenario_from_dict, json_schema, Scenario, Problem,"
        " ScenarioError]",
        "",
    ]
    return "\n".join(lines) + "\n"
