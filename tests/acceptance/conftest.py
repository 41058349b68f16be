"""Browser fixtures of the acceptance suite (``support.browser``): headless Chromium and its
screenshots; the suite starts its own server and worker."""

from support.browser import chromium, shots  # noqa: F401  (fixtures)
