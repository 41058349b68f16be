"""Browser fixtures (``support.browser``): a real server and worker, and headless Chromium."""

from support.browser import (  # noqa: F401  (fixtures)
    admin,
    chromium,
    db_engine_ui,
    editor,
    http,
    page,
    server,
    shots,
    ui_settings,
    viewer,
)
