"""The bundled example scenarios, offered as templates for new scenarios."""

from __future__ import annotations

import json
from typing import Any

from fastapi import APIRouter
from pydantic import BaseModel

from app.api.deps import CallerDep
from app.services.bootstrap import EXAMPLES

router = APIRouter(tags=["scenarios"])


class ExampleOut(BaseModel):
    file: str
    name: str
    description: str
    content: dict[str, Any]


@router.get("/examples")
def examples(c: CallerDep) -> list[ExampleOut]:
    """The example scenarios shipped in ``examples/`` (JSON)."""
    out = []
    for path in sorted(EXAMPLES.glob("*.json")):
        content = json.loads(path.read_text(encoding="utf-8"))
        out.append(ExampleOut(file=path.name, name=str(content.get("name", path.stem)),
                              description=str(content.get("description", "")), content=content))
    return out
