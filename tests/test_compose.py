"""docker-compose.yml: the services, their entry points, and env names that Settings reads."""

from __future__ import annotations

from pathlib import Path

import yaml

from app.cli import build_parser
from contract.settings import Settings

COMPOSE = Path(__file__).resolve().parents[1] / "docker-compose.yml"


def test_compose_services_and_env():
    doc = yaml.safe_load(COMPOSE.read_text())
    services = doc["services"]
    assert set(services) == {"postgres", "redis", "api", "worker"}
    assert all("healthcheck" in s for s in services.values())
    fields = {name.upper() for name in Settings.model_fields}
    commands = build_parser()._subparsers._group_actions[0].choices
    for name in ("api", "worker"):
        svc = services[name]
        assert svc["command"][0] == "ascent" and svc["command"][1] in commands
        assert set(svc["environment"]) <= fields, set(svc["environment"]) - fields
        assert {"DATABASE_URL", "BROKER_URL", "ARTIFACT_ROOT"} <= set(svc["environment"])
        assert any(v.startswith("artifacts:") for v in svc["volumes"])
        assert "container_name" not in svc and "ports" not in services["worker"]
    assert services["api"]["environment"]["BROKER_URL"].startswith("redis://redis")
    assert services["api"]["environment"]["DATABASE_URL"].startswith("postgresql://")
