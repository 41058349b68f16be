"""The FastAPI application factory."""

from __future__ import annotations

from contextlib import asynccontextmanager

from fastapi import FastAPI

from app import api_docs, problems, web
from app.api import openapi
from app.api.csrf import CrossOrigin
from app.api.finite_json import FiniteJSON
from app.api.routes import include_api
from app.limits import BodyLimit
from app.services.dispatch import Dispatcher
from app.services.figcache import BytesCache
from app.services.submissions import Submissions
from app.services.validated import ValidatedVersions
from contract.settings import Settings, get_settings
from storage.db import make_engine


def create_app(settings: Settings | None = None) -> FastAPI:
    """Build the API on ``settings`` (default: the environment). Migrations are run by the
    caller (``ascent serve``/``ascent api`` or the tests), not here."""
    settings = settings or get_settings()
    engine = make_engine(settings.database_url)

    @asynccontextmanager
    async def lifespan(_app: FastAPI):
        web.warm_up()  # once per process, in a background thread
        yield
        engine.dispose()

    app = FastAPI(title="Ascent", version="0.1.0", lifespan=lifespan, docs_url=None,
                  redoc_url=None,
                  description="Launch-vehicle trajectory and GNC workbench: scenarios, jobs, "
                              "results. Errors are RFC 9457 application/problem+json.")
    app.state.settings = settings
    app.state.engine = engine
    app.state.dispatcher = Dispatcher(settings)
    app.state.validated = ValidatedVersions()
    app.state.submissions = Submissions(engine, settings, app.state.validated,
                                        app.state.dispatcher)
    app.state.figures = BytesCache()  # built dashboard figures (app/api/routes/figures.py)
    app.state.contents = BytesCache(32 * 2**20)  # scenario versions' JSON, by version id
    problems.install(app)
    include_api(app)
    web.install(app)
    api_docs.install(app)
    openapi.install(app)
    app.add_middleware(FiniteJSON)  # NaN and Infinity bounce before any route reads the body
    app.add_middleware(BodyLimit, max_bytes=settings.max_request_bytes)
    # outermost: a cross-origin request that a browser sent with the cookie bounces first
    app.add_middleware(CrossOrigin, trusted_origins=settings.trusted_origin_set)
    return app
