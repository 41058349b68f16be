"""Downsampling keeps extremes (min-max) and shape (LTTB) within the requested count."""

from __future__ import annotations

import numpy as np

from presentation.downsample import downsample, lttb_indices, minmax_indices


def test_minmax_keeps_spike():
    y = np.zeros(10_000)
    y[5_123] = 9.0
    y[7_000] = -3.0
    idx = minmax_indices(y, 100)
    assert len(idx) <= 100 and 5_123 in idx and 7_000 in idx and idx[0] == 0


def test_lttb_count_and_ends():
    x = np.linspace(0, 10, 5_000)
    idx = lttb_indices(x, np.sin(x), 200)
    assert len(idx) == 200 and idx[0] == 0 and idx[-1] == 4_999
    assert np.all(np.diff(idx) > 0)


def test_short_series_untouched():
    s = {"time_s": np.arange(5.0), "a": np.arange(5.0)}
    assert downsample(s, 100, "lttb") is s
