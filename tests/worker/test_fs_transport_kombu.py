"""kombu's private hooks that ``contract.fs_transport`` overrides, pinned.

The transport overrides ``Channel._put`` and ``Channel._get`` of kombu's filesystem transport
and reads its folder options; they are private, so pyproject.toml pins kombu to the tested
minor release and this test fails loudly when the installed kombu no longer calls them, or
calls them with other arguments, as kombu 5.7.0 does.
"""

from __future__ import annotations

import inspect

from kombu import Connection
from kombu.transport import filesystem

from contract import fs_transport
from contract.celery_config import FS_TRANSPORT, broker_options

# kombu 5.7.0: the overridden methods' signatures and the channel options the overrides read
SIGNATURES_5_7_0 = {"_put": "(self, queue, payload, **kwargs)", "_get": "(self, queue)"}
OPTIONS_5_7_0 = ("data_folder_in", "data_folder_out", "processed_folder", "store_processed")


def test_the_overridden_methods_keep_their_signatures():
    for name, signature in SIGNATURES_5_7_0.items():
        assert name in vars(filesystem.Channel), f"kombu's filesystem Channel has no {name}"
        assert str(inspect.signature(getattr(filesystem.Channel, name))) == signature
        assert str(inspect.signature(getattr(fs_transport.Channel, name))) == signature
    for option in OPTIONS_5_7_0:
        assert hasattr(filesystem.Channel, option), f"kombu's filesystem Channel lost {option}"
    assert issubclass(fs_transport.Transport, filesystem.Transport)
    assert fs_transport.Transport.Channel is fs_transport.Channel


def test_kombu_sends_and_takes_messages_through_the_overrides(fs_settings, monkeypatch):
    calls: list[str] = []
    for name in SIGNATURES_5_7_0:
        real = getattr(fs_transport.Channel, name)

        def spy(self, *args, _real=real, _name=name, **kwargs):
            calls.append(_name)
            return _real(self, *args, **kwargs)

        monkeypatch.setattr(fs_transport.Channel, name, spy)
    with Connection("filesystem://", transport=FS_TRANSPORT,
                    transport_options=broker_options(fs_settings)) as conn:
        q = conn.SimpleQueue("pinned")
        q.put({"n": 1})
        msg = q.get(timeout=5)
        msg.ack()
        q.close()
    assert msg.payload == {"n": 1}
    assert "_put" in calls and "_get" in calls, calls
