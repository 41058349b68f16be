"""Storage and domain logic shared by the routes, the worker and the CLI (no HTTP here)."""
