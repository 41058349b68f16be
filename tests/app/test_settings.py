"""Settings: defaults under ./var, environment variables, no reading at import time."""

from __future__ import annotations

from contract.settings import Settings, get_settings


def test_defaults_under_var(tmp_path):
    s = Settings(var_dir=tmp_path)
    assert s.database_url == f"sqlite:///{tmp_path / 'ascent.db'}"
    assert s.broker_url == "filesystem://" and s.artifact_root == tmp_path / "artifacts"


def test_environment(monkeypatch):
    monkeypatch.setenv("DATABASE_URL", "postgresql://db/x")
    monkeypatch.setenv("BROKER_URL", "redis://r:6379/0")
    monkeypatch.setenv("MAX_ATTEMPTS", "5")
    get_settings.cache_clear()
    try:
        s = get_settings()
        assert (s.database_url, s.broker_url, s.max_attempts) == ("postgresql://db/x",
                                                                  "redis://r:6379/0", 5)
        assert get_settings() is s
    finally:
        get_settings.cache_clear()
