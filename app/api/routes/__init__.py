"""Routers of /api/v1."""

from fastapi import APIRouter

from app.api.routes import auth, health, jobs, results, scenarios, teams


def api_router() -> APIRouter:
    router = APIRouter(prefix="/api/v1")
    for module in (health, auth, teams, scenarios, jobs, results):
        router.include_router(module.router)
    return router
