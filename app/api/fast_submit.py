"""A fast path for the hottest request, ``POST /api/v1/jobs``, beside its FastAPI route.

The FastAPI route (``app.api.routes.jobs.submit``) is the endpoint's definition: its OpenAPI
entry, and the answer to every request that is not a well-formed submission. A well-formed one
(a credential, a JSON body that ``JobIn`` accepts) is the common case under load, and FastAPI's
request machinery (dependency solving, body handling, response validation, exit stacks) costs
more server time than the submission itself. This middleware answers that case straight from the
ASGI messages, through the same submission queue and the same ``JobOut``; anything else (no
credential, another content type, a body that does not parse or validate) is handed, body
replayed, to the app, whose answer is the canonical one. The responses are byte-equal on both
paths (``tests/app/test_api_fast_submit.py``).
"""

from __future__ import annotations

import json

from pydantic import ValidationError
from starlette.requests import Request
from starlette.responses import Response
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from app import problems
from app.api.deps import chosen_team, credential
from app.api.schemas.jobs import JobIn, JobOut
from app.services.submissions import Submission

PATH = "/api/v1/jobs"
JSON = b"application/json"


class FastSubmit:
    """ASGI middleware, innermost of the app's own (inside the body limit)."""

    def __init__(self, app: ASGIApp):
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if (scope["type"] != "http" or scope["method"] != "POST" or scope["path"] != PATH
                or not _json_content(scope)):
            await self.app(scope, receive, send)
            return
        request = Request(scope)
        body = await _read_body(receive)
        sub = _submission(request, body)
        if sub is None:  # the app answers, as for any request
            await self.app(scope, replay_body(body, receive), send)
            return
        try:
            row = await scope["app"].state.submissions.submit(sub)
        except Exception as err:
            response = problems.known_response(err)
            if response is None:
                raise
        else:
            response = Response(JobOut(**row).model_dump_json().encode(), status_code=201,
                                media_type="application/json")
        await response(scope, receive, send)


def _json_content(scope: Scope) -> bool:
    for name, value in scope["headers"]:
        if name == b"content-type":
            return value == JSON
    return False


def _submission(request: Request, body: bytes) -> Submission | None:
    """The submission, or None where the request is not a well-formed one."""
    try:
        cred = credential(request)
        job = JobIn.model_validate(json.loads(body))
    except (problems.Problem, ValueError, ValidationError):  # JSONDecodeError is a ValueError
        return None
    return Submission(cred, chosen_team(request), job.type, job.scenario_version, job.options)


async def _read_body(receive: Receive) -> bytes:
    chunks = []
    while True:
        msg = await receive()
        if msg["type"] != "http.request":  # the client went away; the app sees it again
            break
        chunks.append(msg.get("body", b""))
        if not msg.get("more_body", False):
            break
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
