"""The interactive API documentation (/docs, /redoc), served with no request leaving the host.

FastAPI's default pages load swagger-ui and redoc from a CDN, so offline they are blank
(``SwaggerUIBundle is not defined``). Here the same pages take the vendored copies under
``frontend/vendor/`` (see ``frontend/VENDOR.md``), served by the UI's static files at
``/ui/vendor/``, and redoc is told not to load Google Fonts. Both pages carry a content
security policy that keeps every load on this host (redoc's side menu links a logo on its
vendor's CDN; the browser does not fetch it).
"""

from __future__ import annotations

from fastapi import FastAPI
from fastapi.openapi.docs import get_redoc_html, get_swagger_ui_html
from fastapi.responses import HTMLResponse

VENDOR = "/ui/vendor"
SWAGGER_JS = f"{VENDOR}/swagger-ui/swagger-ui-bundle.js"
SWAGGER_CSS = f"{VENDOR}/swagger-ui/swagger-ui.css"
FAVICON = f"{VENDOR}/swagger-ui/favicon-32x32.png"
REDOC_JS = f"{VENDOR}/redoc/redoc.standalone.js"
# The pages start their viewer with an inline script; redoc runs its search in a blob: worker.
CSP = ("default-src 'self'; script-src 'self' 'unsafe-inline'; style-src 'self' 'unsafe-inline'; "
       "img-src 'self' data:; worker-src 'self' blob:; connect-src 'self'; font-src 'self' data:; "
       "object-src 'none'; base-uri 'none'; frame-ancestors 'none'")


def _local(page: HTMLResponse) -> HTMLResponse:
    page.headers["Content-Security-Policy"] = CSP
    page.headers["X-Content-Type-Options"] = "nosniff"
    return page


def install(app: FastAPI) -> None:
    """Add /docs and /redoc on local assets; the app is built with docs_url=redoc_url=None."""
    openapi_url = app.openapi_url or "/openapi.json"
    title = f"{app.title}: API"

    def swagger() -> HTMLResponse:
        return _local(get_swagger_ui_html(
            openapi_url=openapi_url, title=title, swagger_js_url=SWAGGER_JS,
            swagger_css_url=SWAGGER_CSS, swagger_favicon_url=FAVICON))

    def redoc() -> HTMLResponse:
        return _local(get_redoc_html(openapi_url=openapi_url, title=title,
                                     redoc_js_url=REDOC_JS, redoc_favicon_url=FAVICON,
                                     with_google_fonts=False))

    app.add_api_route("/docs", swagger, methods=["GET"], include_in_schema=False)
    app.add_api_route("/redoc", redoc, methods=["GET"], include_in_schema=False)
