"""The browser UI: static files of ``frontend/`` under /ui, and plotly.js from the plotly package."""

from __future__ import annotations

from pathlib import Path

from fastapi import FastAPI
from fastapi.responses import FileResponse, RedirectResponse
from starlette.staticfiles import StaticFiles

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


class _UiFiles(StaticFiles):
    """Static files with a content security policy and revalidation on every load."""

    def file_response(self, *args, **kwargs):
        response = super().file_response(*args, **kwargs)
        response.headers["Content-Security-Policy"] = CSP
        response.headers["X-Content-Type-Options"] = "nosniff"
        response.headers["Cache-Control"] = "no-cache"
        return response


def install(app: FastAPI, folder: Path = FRONTEND) -> None:
    """Serve the UI at /ui (and redirect / there) when the frontend folder exists."""
    if not folder.is_dir():
        return

    def plotly_route() -> FileResponse:
        return FileResponse(plotly_js(), media_type="text/javascript",
                            headers={"Cache-Control": "public, max-age=86400"})

    def root() -> RedirectResponse:
        return RedirectResponse(f"{UI_PREFIX}/", status_code=307)

    app.add_api_route(f"{UI_PREFIX}/vendor/plotly.min.js", plotly_route, methods=["GET"],
                      include_in_schema=False)
    app.add_api_route("/", root, methods=["GET"], include_in_schema=False)
    app.mount(UI_PREFIX, _UiFiles(directory=folder, html=True), name="ui")
