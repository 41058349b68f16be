"""Routers of /api/v1."""

from fastapi import APIRouter

from app.api.routes import (
    auth,
    examples,
    figures,
    health,
    jobs,
    montecarlo,
    results,
    scenarios,
    teams,
)


def api_router() -> APIRouter:
    """The routers, the hot ones first: a request is matched against the routes in order."""
    router = APIRouter(prefix="/api/v1")
    for module in (scenarios, jobs, health, auth, teams, examples, montecarlo, results,
                   figures):
        router.include_router(module.router)
    return router
