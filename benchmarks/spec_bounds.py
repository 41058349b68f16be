"""Cost of the scenario number checks: validation of each bundled example with the magnitude
bounds of ``engine.spec.base`` and, as the baseline in the same process, with them stripped
(their validators removed and the models rebuilt). Prints figures and ratios; asserts nothing.

    .venv/bin/python benchmarks/spec_bounds.py [--repeat 200]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from pydantic import AfterValidator  # noqa: E402

from engine.spec import Scenario  # noqa: E402
from engine.spec.base import SpecModel  # noqa: E402


def per_call_ms(content: dict, repeat: int) -> float:
    for _ in range(10):
        Scenario.model_validate(content)
    best = float("inf")
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(repeat // 5):
            Scenario.model_validate(content)
        best = min(best, (time.perf_counter() - t0) / (repeat // 5))
    return best * 1e3


def models(cls: type) -> list[type]:
    out = [cls]
    for sub in cls.__subclasses__():
        out.extend(models(sub))
    return out


def strip_bounds(probe: dict) -> int:
    """Remove the bound validators from every model and rebuild them, pass after pass (a
    model embeds the schemas of its fields' models as they were when it was built) until
    ``probe``, out of bounds, validates."""
    n = 0
    classes = models(SpecModel)[1:]
    for cls in classes:
        for field in cls.model_fields.values():
            kept = [m for m in field.metadata if not isinstance(m, AfterValidator)]
            n += len(field.metadata) - len(kept)
            field.metadata[:] = kept
    for _ in range(10):
        for cls in classes:
            cls.model_rebuild(force=True)
        try:
            Scenario.model_validate(probe)
            return n
        except ValueError:
            continue
    raise RuntimeError("the bounds could not be stripped")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=200)
    args = ap.parse_args()
    examples = {p.name: json.loads(p.read_text()) for p in sorted((ROOT / "examples").glob("*.json"))}
    bounded = {name: per_call_ms(c, args.repeat) for name, c in examples.items()}
    probe = json.loads(json.dumps(examples["small_launcher_2stage.json"]))
    probe["vehicle"]["elements"][0]["dry_mass_kg"] = 1e308
    n = strip_bounds(probe)
    print(f"{n} bound validators stripped for the baseline")
    for name, content in examples.items():
        base = per_call_ms(content, args.repeat)
        print(f"{name}: {bounded[name]:.2f} ms with bounds, {base:.2f} ms without "
              f"(ratio {bounded[name] / base:.2f})")


if __name__ == "__main__":
    main()
