"""Scenario versions already validated in this process, by content hash, with their sample bound.

A stored version was validated when it was saved and never changes, so job submission needs
only its sample bound: computed once per content hash (by a full validation) and then read from
this bounded cache, which the app owns (``app.state.validated``).
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable


class ValidatedVersions:
    def __init__(self, max_entries: int = 4096):
        self.max_entries = max_entries
        self._bounds: OrderedDict[str, int] = OrderedDict()
        self._lock = threading.Lock()

    def sample_bound(self, content_hash: str, compute: Callable[[], int]) -> int:
        """The cached bound of ``content_hash``, else ``compute()`` (which validates and may
        raise; a failure is not cached)."""
        with self._lock:
            bound = self._bounds.get(content_hash)
            if bound is not None:
                self._bounds.move_to_end(content_hash)
                return bound
        bound = compute()
        with self._lock:
            self._bounds[content_hash] = bound
            while len(self._bounds) > self.max_entries:
                self._bounds.popitem(last=False)
        return bound

    def __len__(self) -> int:
        return len(self._bounds)
