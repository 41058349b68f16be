"""Monte Carlo campaigns: dispersions, per-sample seeds, chunked runs, statistics.

``run_campaign(scenario, ...) -> CampaignResult`` runs the campaign of ``scenario.dispersions``;
``rerun_sample(scenario, k, seed)`` re-runs one sample alone, bit for bit. See ``sampling`` for
the seeding rule and ``parameters`` for which fields take the fast path (p only); with a
``loads`` section every sample's loads are computed too (``loads``).
"""

from .result import CampaignInfo, CampaignResult, merge
from .run import rerun_sample, run_campaign, run_in_batches, split
from .runner import SampleRunner

__all__ = ["CampaignInfo", "CampaignResult", "SampleRunner", "merge", "rerun_sample",
           "run_campaign", "run_in_batches", "split"]
