"""The server does what its OpenAPI document says: schemathesis, every check, against a live server.

``schemathesis run`` (its examples, coverage, fuzzing and stateful phases) with every check it
has: no 5xx, each status code, content type, header and body as documented (the errors as
problem+json), schema-valid input accepted and invalid input refused, 405 with a right ``Allow``
for an undocumented method. Exceptions, each with its reason, are in ``schemathesis.toml``
beside this file. The run is bounded (a few examples per operation) and derandomized (a fixed
seed), so it is the same run each time.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from sqlmodel import Session

from contract.settings import Settings
from storage.db import make_engine
from storage.migrate import upgrade
from storage.models import Result
from support.accounts import make_member
from support.jobs import make_job
from support.live import live_api
from support.scenarios import small

CONFIG = Path(__file__).with_name("schemathesis.toml")
EXAMPLES = 5  # per operation and phase (the coverage phase, about 1,200 requests, has no bound)
CLI = "import sys; from schemathesis.cli import schemathesis; sys.exit(schemathesis())"


@pytest.fixture(scope="module")
def fuzz_site(tmp_path_factory):
    """A migrated SQLite database with an admin (API key), a scenario and a job with a result
    (id 1 of each: a generated id finds something)."""
    tmp = tmp_path_factory.mktemp("fuzz")
    url = f"sqlite:///{tmp / 'fuzz.db'}"
    upgrade(url)
    engine = make_engine(url)
    member = make_member(engine, "admin")
    job_id = make_job(engine, member.team_id, small())
    with Session(engine) as db:
        db.add(Result(job_id=job_id, summary={"ok": True}))
        db.commit()
    engine.dispose()
    return Settings(var_dir=tmp / "var", database_url=url, max_request_bytes=100_000), member


def test_the_server_conforms_to_its_openapi(fuzz_site, tmp_path):
    settings, member = fuzz_site
    with live_api(settings) as base:
        run = subprocess.run(
            [sys.executable, "-c", CLI, "--config-file", str(CONFIG), "run",
             f"{base}/openapi.json", "-H", f"Authorization: Bearer {member.key}",
             "--max-examples", str(EXAMPLES), "--seed", "1", "--workers", "1",
             "--no-color"],
            cwd=tmp_path, capture_output=True, text=True, timeout=600)  # its cache: there
    out = run.stdout + run.stderr
    assert run.returncode == 0, out[-20000:]
    assert " passed" in out and "failure" not in out.split("SUMMARY")[-1], out[-5000:]
