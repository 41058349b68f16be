"""The filesystem broker keeps all its files under VAR_DIR/broker, none in the working dir."""

from __future__ import annotations

from app.services.dispatch import Dispatcher


def test_filesystem_broker_writes_only_under_broker_dir(fs_settings, tmp_path, monkeypatch):
    cwd = tmp_path / "cwd"
    cwd.mkdir()
    monkeypatch.chdir(cwd)
    Dispatcher(fs_settings).enqueue(1)
    assert list(cwd.iterdir()) == []  # kombu's default control folder is ./control
    broker = fs_settings.broker_dir
    assert list((broker / "control").glob("*.exchange"))
    assert len(list((broker / "queue").glob(f"*.{fs_settings.queue}.msg"))) == 1
