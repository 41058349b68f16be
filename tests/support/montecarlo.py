"""Monte Carlo checks shared by the in-process and end-to-end tests."""

from __future__ import annotations

import numpy as np
import pyarrow.parquet as pq

from engine.montecarlo import run_campaign
from engine.spec import scenario_from_dict


def assert_same_table(path, content, options) -> None:
    """The samples table at ``path`` equals a local campaign of the same seed, bit for bit on
    every scalar column (and equal on status)."""
    local = run_campaign(scenario_from_dict(content), samples=options["samples"],
                         seed=options["seed"]).to_pandas()
    remote = pq.read_table(path).to_pandas()
    assert list(remote["sample"]) == list(range(options["samples"]))
    assert list(remote.columns) == list(local.columns)
    for c in local.columns:
        if c not in ("status", "message"):
            np.testing.assert_array_equal(remote[c].to_numpy(), local[c].to_numpy(), err_msg=c)
    assert list(remote["status"]) == list(local["status"])
