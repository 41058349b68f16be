"""ASGI middleware refusing cross-origin state-changing requests that a browser sent on its own.

The session cookie is ``SameSite=Lax``, which keeps it off cross-*site* requests only: a page
on another port of the same host, or on a sibling subdomain, is the same site, and its form
``POST /api/v1/jobs/{id}/cancel`` (or ``/auth/logout``) arrives with the cookie. Every
POST, PUT, PATCH and DELETE that carries no ``Authorization`` header (the cookie is then its
credential, or it signs in) must therefore come from this server's own pages:

- ``Sec-Fetch-Site: same-origin`` (or ``none``, a request the user made) passes;
- otherwise its ``Origin`` (or, without one, the origin of its ``Referer``) must be this
  server's (``Host`` of the request) or one of ``TRUSTED_ORIGINS``;
- a request with none of these headers passes: browsers send ``Origin`` with every
  cross-origin POST, PUT, PATCH and DELETE, so a request without it is no browser's (the CLI,
  curl, a script), and it holds no cookie that a browser attached for it.

A request with ``Authorization`` (an API key) is exempt: a page on another origin cannot add
that header without a CORS preflight, which this server never grants. The refusal is a 403
problem+json, before the app reads the body.
"""

from __future__ import annotations

from urllib.parse import urlsplit

from starlette.types import ASGIApp, Receive, Scope, Send

from app.problems import problem_response

SAFE_METHODS = frozenset({"GET", "HEAD", "OPTIONS", "TRACE"})
_TRUSTED_SITES = frozenset({"same-origin", "none"})


def origin_of(url: str) -> str | None:
    """``scheme://host[:port]`` of ``url`` (lower case); None when it has none."""
    parts = urlsplit(url)
    if not parts.scheme or not parts.netloc:
        return None
    return f"{parts.scheme}://{parts.netloc}".lower()


def refusal(method: str, headers: dict[bytes, bytes], trusted: frozenset[str]) -> str | None:
    """Why a request is refused as cross-origin, or None when it passes (see the module)."""
    if method in SAFE_METHODS or b"authorization" in headers:
        return None
    site = headers.get(b"sec-fetch-site", b"").decode("latin-1").lower()
    if site in _TRUSTED_SITES:
        return None
    raw = headers.get(b"origin") or headers.get(b"referer")
    if raw is None:
        return f"the browser says it came from {site!r}, with no Origin" if site else None
    text = raw.decode("latin-1").strip()
    origin = "null" if text.lower() == "null" else origin_of(text)
    if origin in trusted:
        return None
    host = headers.get(b"host", b"").decode("latin-1").lower()
    if origin not in (None, "null") and host and urlsplit(origin).netloc == host:
        return None
    return (f"its origin {origin or text!r} is not this server's ({host!r}); add it to "
            "TRUSTED_ORIGINS to allow it")


class CrossOrigin:
    """The check of the module, on every HTTP request (outermost of the app's middleware)."""

    def __init__(self, app: ASGIApp, trusted_origins: frozenset[str] = frozenset()):
        self.app = app
        self.trusted = trusted_origins

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] == "http" and scope["method"] not in SAFE_METHODS:
            why = refusal(scope["method"], dict(scope["headers"]), self.trusted)
            if why is not None:
                detail = f"cross-origin {scope['method']} refused: {why}"
                await problem_response(403, detail, title="Cross-origin request refused")(
                    scope, receive, send)
                return
        await self.app(scope, receive, send)
