"""The filesystem broker keeps all its files under VAR_DIR/broker, none in the working dir."""

from __future__ import annotations

from app.services.dispatch import Dispatcher
from contract.celery_config import FS_TRANSPORT, broker_options


def test_filesystem_broker_writes_only_under_broker_dir(fs_settings, tmp_path, monkeypatch):
    cwd = tmp_path / "cwd"
    cwd.mkdir()
    monkeypatch.chdir(cwd)
    Dispatcher(fs_settings).enqueue(1)
    assert list(cwd.iterdir()) == []  # kombu's default control folder is ./control
    broker = fs_settings.broker_dir
    assert list((broker / "control").glob("*.exchange"))
    assert len(list((broker / "queue").glob(f"*.{fs_settings.queue}.msg"))) == 1


def test_consumer_never_sees_a_half_written_message(fs_settings, monkeypatch):
    """kombu's stock filesystem transport creates a message file under its final name and then
    writes it, so a consumer polling in between moves an empty file and the job is lost
    (seen as a job left queued). Ours writes under a ``.part`` name and renames it into place:
    at the moment of the write no file of the queue exists yet."""
    from contract import fs_transport

    queue_dir = fs_settings.broker_dir / "queue"
    seen_while_writing: list[list[str]] = []
    real_open = open

    def spying_open(path, mode="r", *args, **kwargs):
        if "w" in mode and str(path).endswith(".msg.part"):
            seen_while_writing.append(sorted(p.name for p in queue_dir.glob(
                f"*.{fs_settings.queue}.msg")))
        return real_open(path, mode, *args, **kwargs)

    monkeypatch.setattr(fs_transport, "open", spying_open, raising=False)
    Dispatcher(fs_settings).enqueue(1)
    Dispatcher(fs_settings).enqueue(2)
    assert [len(names) for names in seen_while_writing] == [0, 1]
    assert len(list(queue_dir.glob(f"*.{fs_settings.queue}.msg"))) == 2


def _drain(options: dict, out, done) -> None:
    """A consumer process (a worker's shape): takes messages until told the producer is done
    and the queue is empty, then reports what it got."""
    from kombu import Connection

    got = []
    with Connection("filesystem://", transport=FS_TRANSPORT,
                    transport_options=options) as conn:
        q = conn.SimpleQueue("once")
        while not (done.is_set() and q.qsize() == 0):
            try:
                msg = q.get(timeout=0.05)
            except q.Empty:
                continue
            msg.ack()
            got.append(msg.payload)
        q.close()
    out.put(got)


def test_messages_are_consumed_once_each(fs_settings):
    """Two consumer processes starting and draining one folder while a producer writes: every
    message exactly once. (Processes, as workers are: two kombu connections in threads of one
    process share kombu's in-process state and are not what a deployment runs.)"""
    import multiprocessing

    from kombu import Connection

    sent = 300
    options = broker_options(fs_settings)
    ctx = multiprocessing.get_context("fork")
    out, done = ctx.Queue(), ctx.Event()
    consumers = [ctx.Process(target=_drain, args=(options, out, done)) for _ in range(2)]
    for c in consumers:
        c.start()
    try:
        with Connection("filesystem://", transport=FS_TRANSPORT,
                        transport_options=options) as conn:
            q = conn.SimpleQueue("once")
            for i in range(sent):
                q.put(i)
            q.close()
        done.set()
        received = out.get(timeout=60) + out.get(timeout=60)
    finally:
        for c in consumers:
            c.join(10)
            if c.is_alive():
                c.kill()
    assert sorted(received) == list(range(sent))
