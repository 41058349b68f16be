"""Requirements: a safe expression language over run summaries, and campaign probabilities.

``parse`` (pure Python, cheap) checks an expression; ``evaluate`` gives pass/fail and the margin
on one run; ``requirement_probability`` and ``wilson_interval`` give the probability of success
over a campaign. The numerics load on first use.
"""

from typing import Any

from .parser import RequirementSyntaxError, parse

_LAZY = {
    "evaluate": "evaluate", "evaluate_all": "evaluate", "check_all": "evaluate", "evaluate_expression": "evaluate",
    "Namespace": "evaluate", "RequirementError": "evaluate", "Verdict": "evaluate",
    "flatten_summary": "evaluate", "namespace_from_result": "evaluate",
    "wilson_interval": "probability", "requirement_probability": "probability",
    "RequirementProbability": "probability", "intervals_narrow": "probability",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(f"{__name__}.{_LAZY[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = ["RequirementSyntaxError", "parse", *_LAZY]
