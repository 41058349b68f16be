"""The look of the exported figures: the ``plotly_white`` template written into each figure's
own layout and traces, and no ``layout.template``.

plotly.js resolves every attribute of a figure with a template through it; written in, the
figure JSON carries no template of its own (``benchmarks/dashboard_draw.py`` measures the
draw), and it reads as what it draws. The figure looks the same: the template's layout values
sit under the figure's own (a figure's value wins, as over a template), on every x and y axis,
each shape and annotation (its ``shapedefaults`` and ``annotationdefaults``) and each trace of
a type it styles. The entries for the subplots a 2-D figure never has (polar, ternary, 3-D
scene, geo, colour axis) are left out: written into a layout, they would create them.
"""

from __future__ import annotations

import copy
import functools
import re
from collections.abc import Mapping
from typing import Any

import plotly.graph_objects as go

from presentation.figures._style import TEMPLATE

_UNUSED = ("polar", "ternary", "scene", "geo", "coloraxis", "mapbox", "map", "smith")
_AXIS = re.compile(r"([xy])axis\d*")


@functools.cache
def _template(name: str) -> tuple[dict[str, Any], dict[str, list[dict[str, Any]]]]:
    """(layout, data) of the template ``name`` as plain JSON, built once per process."""
    import plotly.io as pio

    exported = go.Figure(layout={"template": pio.templates[name]}).to_dict()["layout"]["template"]
    layout = {k: v for k, v in exported.get("layout", {}).items() if k not in _UNUSED}
    return layout, exported.get("data", {})


def _under(base: Mapping[str, Any], own: Mapping[str, Any]) -> dict[str, Any]:
    """``own`` over a deep copy of ``base``, merged through nested dicts."""
    out = copy.deepcopy(dict(base))
    for key, value in own.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), dict):
            out[key] = _under(out[key], value)
        else:
            out[key] = value
    return out


def inline_template(figure: dict[str, Any], name: str = TEMPLATE) -> dict[str, Any]:
    """``figure`` (a figure dict) with the template ``name`` written in; in place, returned."""
    base, data = _template(name)
    layout = {k: v for k, v in figure.get("layout", {}).items() if k != "template"}
    axes = {k for k in layout if _AXIS.fullmatch(k)} | {"xaxis", "yaxis"}
    for key in axes:
        layout[key] = _under(base.get(_AXIS.fullmatch(key).group(1) + "axis", {}),
                             layout.get(key) or {})
    for key, defaults in (("shapes", "shapedefaults"), ("annotations", "annotationdefaults")):
        if layout.get(key):
            layout[key] = [_under(base.get(defaults, {}), item) for item in layout[key]]
    rest = {k: v for k, v in base.items()
            if not (_AXIS.fullmatch(k) or k in ("shapedefaults", "annotationdefaults"))}
    figure["layout"] = _under(rest, layout)
    seen: dict[str, int] = {}
    traces = []
    for trace in figure.get("data", []):
        kind = trace.get("type", "scatter")
        styles = data.get(kind) or [{}]
        i = seen.get(kind, 0)
        seen[kind] = i + 1
        style = {k: v for k, v in styles[i % len(styles)].items() if k != "type"}
        traces.append(_under(style, trace) if style else trace)
    figure["data"] = traces
    return figure


def export(fig: go.Figure) -> dict[str, Any]:
    """``fig.to_dict()`` with its template written in (``inline_template``)."""
    return inline_template(fig.to_dict())
