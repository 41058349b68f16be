"""The browser UI: static files of ``frontend/`` under /ui, and plotly.js from the plotly package."""

from __future__ import annotations

import contextlib
import functools
import gzip
import hashlib
import threading
from pathlib import Path

from fastapi import FastAPI, Request
from fastapi.responses import RedirectResponse, Response
from starlette.staticfiles import StaticFiles

from app.services.figcache import accepts_gzip

FRONTEND = Path(__file__).resolve().parents[1] / "frontend"
UI_PREFIX = "/ui"
# The page loads nothing from elsewhere; plotly injects inline styles and draws data: images.
CSP = ("default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; "
       "img-src 'self' data: blob:; connect-src 'self'; font-src 'self' data:; "
       "object-src 'none'; base-uri 'none'; frame-ancestors 'none'")


def plotly_js() -> Path:
    """``plotly.min.js`` as installed with the plotly Python package (never copied)."""
    import plotly

    return Path(plotly.__file__).resolve().parent / "package_data" / "plotly.min.js"


@functools.cache
def _plotly_bytes() -> tuple[bytes, bytes, str]:
    """``plotly.min.js`` (4.8 MB), gzipped (1.5 MB) and its ETag: read and compressed once per
    process, then answered from memory."""
    raw = plotly_js().read_bytes()
    etag = f'"plotly-{hashlib.sha256(raw).hexdigest()[:20]}"'
    return raw, gzip.compress(raw, compresslevel=6, mtime=0), etag


def plotly_response(request: Request) -> Response:
    """plotly.js, cached by the browser for a day, then revalidated by ETag (304)."""
    raw, gzipped, etag = _plotly_bytes()
    headers = {"Cache-Control": "public, max-age=86400", "ETag": etag, "Vary": "Accept-Encoding",
               "X-Content-Type-Options": "nosniff"}
    if request.headers.get("if-none-match") == etag:
        return Response(status_code=304, headers=headers)
    if accepts_gzip(request.headers.get("accept-encoding")):
        return Response(gzipped, media_type="text/javascript",
                        headers={**headers, "Content-Encoding": "gzip"})
    return Response(raw, media_type="text/javascript", headers=headers)


class _UiFiles(StaticFiles):
    """Static files with a content security policy and revalidation on every load (the ETag
    and Last-Modified of StaticFiles answer an unchanged file with 304)."""

    def file_response(self, *args, **kwargs):
        response = super().file_response(*args, **kwargs)
        response.headers["Content-Security-Policy"] = CSP
        response.headers["X-Content-Type-Options"] = "nosniff"
        response.headers["Cache-Control"] = "no-cache"
        return response


_warmed = threading.Event()


def _warm_figures() -> None:
    """Import the figure builders and draw a tiny dashboard once, so the first real one does
    not pay for importing plotly's graph objects and loading their validators."""
    import numpy as np
    import pyarrow.parquet  # noqa: F401  (the series reader: ~0.15 s to import)

    from presentation.figures.sixdof import CHANNELS
    from presentation.figures.web import FIGURE_CHANNELS, web_figures

    t = np.linspace(0.0, 2.0, 3)
    series = {"time_s": t.tolist(), **{k: (t + 1.0).tolist() for k in FIGURE_CHANNELS + CHANNELS}}
    web_figures(series, {}, [{"name": "lift-off", "time_s": 0.0}], {"max_q_Pa": 1.0})


def warm_up() -> None:
    """Start ``_warm_figures`` (and the plotly.js gzip) in a background thread, once per
    process: a server answers its first dashboard as fast as the next ones."""
    if _warmed.is_set():
        return
    _warmed.set()

    def run() -> None:
        with contextlib.suppress(Exception):  # an optimisation only: the routes do it anyway
            _warm_figures()
            _plotly_bytes()

    threading.Thread(target=run, name="ascent-warm-up", daemon=True).start()


def install(app: FastAPI, folder: Path = FRONTEND) -> None:
    """Serve the UI at /ui (and redirect / there) when the frontend folder exists."""
    if not folder.is_dir():
        return

    def root() -> RedirectResponse:
        return RedirectResponse(f"{UI_PREFIX}/", status_code=307)

    app.add_api_route(f"{UI_PREFIX}/vendor/plotly.min.js", plotly_response, methods=["GET"],
                      include_in_schema=False)
    app.add_api_route("/", root, methods=["GET"], include_in_schema=False)
    app.mount(UI_PREFIX, _UiFiles(directory=folder, html=True), name="ui")
