"""Browser fixtures: a real uvicorn server, a real Celery worker and headless Chromium.

A conftest imports the fixtures it uses (tests/browser, tests/acceptance). Chromium is the Debian package at /usr/bin/chromium, driven by Playwright for Python (never
``playwright install``). Without it the tests skip with a reason, except under CI=true, where
they fail.
"""

from __future__ import annotations

import contextlib
import os
import secrets
from pathlib import Path

import httpx
import pytest

from contract.settings import Settings
from storage.migrate import upgrade

CHROMIUM = os.environ.get("ASCENT_CHROMIUM", "/usr/bin/chromium")
CHROMIUM_ARGS = ["--no-sandbox", "--disable-background-networking", "--disable-component-update",
                 "--disable-sync", "--no-first-run", "--disable-gpu"]
ROOT = Path(__file__).resolve().parents[2]
SCREENSHOTS = ROOT / "var" / "test-artifacts" / "screenshots"


def _unavailable(reason: str) -> None:
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(f"browser tests cannot run (CI=true): {reason}")
    pytest.skip(reason)


def playwright_api():
    """Playwright's sync API module, for a test module to import before its steps: a laptop
    without the test extras skips the module; CI has them and must not skip."""
    try:
        from playwright import sync_api
    except ImportError:
        if os.environ.get("CI", "").lower() == "true":
            raise
        pytest.skip("playwright is not installed (pip install -e '.[test]')",
                    allow_module_level=True)
    return sync_api


@pytest.fixture(scope="module")
def chromium():
    """A headless Chromium launched by Playwright (module ``playwright.sync_api``), one per test
    module: Playwright's sync API runs an event loop on the main thread while it is open, so a
    browser kept for the session would break every later test that starts a loop of its own
    (``asyncio.run``), and a second directory's ``sync_playwright`` with it."""
    if not Path(CHROMIUM).exists():
        _unavailable(f"no Chromium at {CHROMIUM} (apt-get install -y chromium)")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError as err:
        _unavailable(f"playwright is not installed: {err}")
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, headless=True, args=CHROMIUM_ARGS)
        yield browser
        browser.close()


def ui_settings_in(tmp: Path, **overrides) -> Settings:
    """Settings of a fresh app under ``tmp``: SQLite (migrated), the filesystem broker on a
    queue of its own, a quick heartbeat and reaper (and ``overrides``)."""
    quick = {"heartbeat_interval_s": 0.3, "heartbeat_timeout_s": 10.0, "reaper_interval_s": 1.0,
             "job_time_limit_s": 300}
    s = Settings(var_dir=tmp / "var", database_url=f"sqlite:///{tmp / 'ascent.db'}",
                 broker_url="filesystem://", queue=f"ascent-ui-{secrets.token_hex(4)}",
                 **(quick | overrides))
    upgrade(s.database_url)
    s.artifact_root.mkdir(parents=True, exist_ok=True)
    return s


@pytest.fixture(scope="module")
def ui_settings(tmp_path_factory):
    return ui_settings_in(tmp_path_factory.mktemp("ui"))


@contextlib.contextmanager
def serving(settings: Settings, log: Path, processes: int = 1):
    """Base URL of the app (API and UI) with a worker subprocess of ``processes`` consuming
    its queue."""
    from support.live import kill_worker, live_api, start_worker

    worker = start_worker(settings, log, processes=processes)
    try:
        with live_api(settings) as base:
            yield base
    finally:
        kill_worker(worker)


@pytest.fixture(scope="module")
def server(ui_settings, tmp_path_factory, chromium):
    """Base URL of the app (API and UI) with one worker subprocess consuming its queue."""
    with serving(ui_settings, tmp_path_factory.mktemp("worker") / "worker.log") as base:
        yield base


@pytest.fixture(scope="module")
def db_engine_ui(ui_settings):
    from storage.db import make_engine

    engine = make_engine(ui_settings.database_url)
    yield engine
    engine.dispose()


@pytest.fixture(scope="module")
def editor(db_engine_ui):
    from support.accounts import make_member

    return make_member(db_engine_ui, "editor")


@pytest.fixture(scope="module")
def admin(db_engine_ui):
    """The admin of a team of their own (no other member)."""
    from support.accounts import make_member

    return make_member(db_engine_ui, "admin")


@pytest.fixture(scope="module")
def viewer(db_engine_ui, editor):
    from support.accounts import make_member

    return make_member(db_engine_ui, "viewer", editor.team_id)


@pytest.fixture
def http(server):
    with httpx.Client(base_url=server, timeout=30) as client:
        yield client


@pytest.fixture
def page(chromium, server):
    """A fresh browser context and page; JavaScript errors on the page fail the test."""
    context = chromium.new_context(viewport={"width": 1400, "height": 900})
    pg = context.new_page()
    errors: list[str] = []
    pg.on("pageerror", lambda exc: errors.append(str(exc)))
    pg.set_default_timeout(20_000)
    yield pg
    context.close()
    assert not errors, f"JavaScript errors on the page: {errors}"


@pytest.fixture(scope="session")
def shots():
    """``shots(page, name)`` saves a full-page screenshot under var/test-artifacts/screenshots."""
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)

    def take(pg, name: str) -> Path:
        path = SCREENSHOTS / f"{name}.png"
        pg.evaluate("window.scrollTo(0, 0)")  # the sticky top bar stays on top
        pg.screenshot(path=str(path), full_page=True)
        return path

    return take
