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
    router = APIRouter(prefix="/api/v1")
    for module in (health, auth, teams, scenarios, examples, jobs, montecarlo, results,
                   figures):
        router.include_router(module.router)
    return router
