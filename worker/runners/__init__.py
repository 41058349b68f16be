"""Engine adapters by job type, one module each. A runner takes the scenario JSON, options and
callbacks, writes its files into a folder and returns what the result row records
(``worker.runners.output.RunOutput``). Which runner serves which type is the job-type table's
(``contract.jobtypes``)."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from contract.jobtypes import JOB_TYPES, JobType, entry, resolve


def runner_for(job_type: str, types: Mapping[str, JobType] = JOB_TYPES) -> Callable[..., Any]:
    """The runner of ``job_type``'s entry in ``types`` (imports the engine only when called);
    a ``LookupError`` for a type the table lacks."""
    return resolve(entry(job_type, types).runner)
