"""ASGI middleware refusing JSON request bodies that hold a non-finite number.

Python's JSON parser accepts the tokens ``NaN``, ``Infinity`` and ``-Infinity`` (not JSON, RFC
8259 section 6) and turns a literal beyond the float range (``1e999``) into infinity. Such a
number reached the engine (a job failed on a step size underflow) or a database that stored it
as ``null``. Every JSON body is therefore checked at the door: a 422 problem+json with the
path of each non-finite number (``content.vehicle.elements[0].dry_mass_kg``).

The check is a byte scan for the three tokens and for an exponent of three digits or more;
only a body that has one is parsed, with hooks that mark the non-finite numbers.
"""

from __future__ import annotations

import json
import math
import re
from typing import Any

from starlette.types import ASGIApp, Message, Receive, Scope, Send

from app.problems import problem_response

# a float beyond 1.8e308 has an exponent of three digits, or 309 digits before its point
_SUSPECT = re.compile(rb"NaN|Infinity|[eE][+]?0*[0-9]{3}|[0-9]{309}")
MESSAGE = "must be a finite number (NaN and Infinity are not JSON numbers)"


class _NonFinite:
    """A non-finite number met by the parser (a marker, found again by ``nonfinite_paths``)."""

    __slots__ = ("token",)

    def __init__(self, token: str):
        self.token = token


def _float(text: str) -> float | _NonFinite:
    value = float(text)
    return value if math.isfinite(value) else _NonFinite(text)


def nonfinite_paths(body: bytes) -> list[str]:
    """Field paths (``a.b[2].c``) of the non-finite numbers in JSON ``body``; [] when there
    are none or the body is no JSON (the route reports that)."""
    if not _SUSPECT.search(body):
        return []
    try:
        data = json.loads(body, parse_constant=_NonFinite, parse_float=_float)
    except ValueError:  # not JSON (UnicodeDecodeError and JSONDecodeError are ValueErrors)
        return []
    out: list[str] = []
    _walk(data, "", out)
    return out


def _walk(node: Any, path: str, out: list[str]) -> None:
    if isinstance(node, _NonFinite):
        out.append(path)
    elif isinstance(node, dict):
        for key, value in node.items():
            _walk(value, f"{path}.{key}" if path else str(key), out)
    elif isinstance(node, list):
        for k, value in enumerate(node):
            _walk(value, f"{path}[{k}]", out)


def _is_json(scope: Scope) -> bool:
    for name, value in scope["headers"]:
        if name == b"content-type":
            media = value.split(b";", 1)[0].strip().lower()
            return media == b"application/json" or media.endswith(b"+json")
    return False


class FiniteJSON:
    def __init__(self, app: ASGIApp):
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http" or scope["method"] in ("GET", "HEAD") or not _is_json(scope):
            await self.app(scope, receive, send)
            return
        body = await _read_body(receive)
        if body is None:  # the client went away: nobody to answer
            return
        paths = nonfinite_paths(body)
        if paths:
            errors = [{"path": p, "message": MESSAGE} for p in paths]
            await problem_response(422, "the request is not valid", errors=errors)(
                scope, receive, send)
            return
        await self.app(scope, replay_body(body, receive), send)


async def _read_body(receive: Receive) -> bytes | None:
    """The whole body; None when the client went away before its end."""
    chunks = []
    while True:
        msg = await receive()
        if msg["type"] != "http.request":
            return None
        chunks.append(msg.get("body", b""))
        if not msg.get("more_body", False):
            return b"".join(chunks)


def replay_body(body: bytes, receive: Receive) -> Receive:
    """A ``receive`` that gives ``body`` once, as one message, then the real channel's."""
    sent = False

    async def replay() -> Message:
        nonlocal sent
        if not sent:
            sent = True
            return {"type": "http.request", "body": body, "more_body": False}
        return await receive()

    return replay
