"""Property-based run over the OpenAPI document: no input makes the server answer 5xx."""

from __future__ import annotations

import pytest
import schemathesis
from hypothesis import HealthCheck, given, settings
from schemathesis.checks import not_a_server_error

from app.db import make_engine
from app.main import create_app
from app.migrate import upgrade
from app.settings import Settings
from support.accounts import make_member


@pytest.fixture(scope="module")
def fuzz_app(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("fuzz")
    url = f"sqlite:///{tmp / 'fuzz.db'}"
    upgrade(url)
    engine = make_engine(url)
    member = make_member(engine, "admin")
    engine.dispose()
    app = create_app(Settings(var_dir=tmp / "var", database_url=url, max_request_bytes=100_000))
    return app, member


def _fuzz(operation, headers) -> None:
    @given(case=operation.as_strategy())
    @settings(max_examples=20, deadline=None, derandomize=True, database=None,
              suppress_health_check=list(HealthCheck))
    def check(case) -> None:
        case.call_and_validate(headers=headers, checks=[not_a_server_error])

    check()


def test_no_server_errors(fuzz_app):
    app, member = fuzz_app
    schema = schemathesis.openapi.from_asgi("/openapi.json", app).exclude(path_regex="/events$")
    count = 0
    for result in schema.get_all_operations():
        _fuzz(result.ok(), member.headers)
        count += 1
    assert count >= 20
