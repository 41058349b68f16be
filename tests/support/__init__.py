"""Test helpers (importable as ``support`` from tests/)."""
