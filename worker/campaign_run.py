"""The two Monte Carlo task bodies: run one chunk of samples, aggregate a counted campaign."""

from __future__ import annotations

import json
import logging
from functools import lru_cache

from sqlalchemy.engine import Engine
from sqlmodel import Session, select

from contract.settings import Settings
from contract.tasks import MC_AGGREGATE
from storage.models import TERMINAL_STATES, JobState, McChunk
from worker import campaign as mc
from worker.beats import aggregate_target, chunk_target
from worker.execute import final_state, store_result
from worker.heartbeat import Heartbeat, shared_heartbeat
from worker.monitor import LostOwnership
from worker.runners import montecarlo as files

log = logging.getLogger(__name__)


@lru_cache(maxsize=2)
def _runner(content: str, samples: int, seed: int, dof: int):
    """The campaign's SampleRunner, kept by this worker process for its next chunks: its
    simulator (phase functions built, compiled code loaded) and its envelope grid are then
    made once per process and campaign, not once per chunk."""
    from engine import SampleRunner
    from engine.spec import scenario_from_dict

    return SampleRunner(scenario_from_dict(json.loads(content)), samples, seed, dof=dof)


def _stop_reason(parent: mc.Parent | None) -> str | None:
    """Why a task of this parent must not run (None: it may)."""
    if parent is None:
        return "missing"
    if parent.state in TERMINAL_STATES:
        return "skipped"
    if parent.cancel_requested:
        return "cancelled"
    return None


def run_chunk(engine: Engine, settings: Settings, job_id: int, a: int, b: int,
              send: mc.Send, heart: Heartbeat | None = None) -> str:
    """Samples [a, b) of the parent's campaign; idempotent (a counted or running chunk is
    skipped, and a re-run rewrites the same part). The chunk claims its own attempt, so a lost
    chunk costs itself an attempt, never its parent job one."""
    parent = mc.load_parent(engine, job_id)
    reason = _stop_reason(parent)
    if reason == "cancelled":
        mc.end(engine, job_id, JobState.cancelled, "cancelled")
    if reason is not None:
        return reason
    attempt = mc.claim_chunk(engine, job_id, a, settings.heartbeat_timeout_s,
                             settings.max_attempts)
    if attempt is None:
        return "duplicate"
    with _heart(heart, settings).beating(chunk_target(job_id, a, attempt)):
        return _chunk_attempt(engine, settings, parent, job_id, (a, b, attempt), send)


def _chunk_attempt(engine: Engine, settings: Settings, parent: mc.Parent, job_id: int,
                   chunk: tuple[int, int, int], send: mc.Send) -> str:
    a, b, attempt = chunk
    watch = mc.ParentWatch(engine, job_id, a, attempt, settings.heartbeat_interval_s)
    opts = parent.options
    try:
        content = json.dumps(parent.content, sort_keys=True)
        runner = _runner(content, int(opts["samples"]), int(opts["seed"]),
                         int(opts.get("dof", 3)))
        res = runner.run_range(a, b, should_cancel=watch.should_cancel)
        files.save_part(res, files.chunk_dir(mc.job_dir(settings, parent, job_id), a, b))
    except LostOwnership:
        log.warning("montecarlo job %s chunk %s attempt %s lost ownership", job_id, a, attempt)
        return "lost"
    except InterruptedError:
        if watch.cancel_requested:
            mc.end(engine, job_id, JobState.cancelled, "cancelled")
        return "cancelled"
    except Exception as err:  # the campaign's outcome, not the worker's
        return mc.fail(engine, job_id, f"chunk {a}-{b}", err)
    count = mc.count_done(engine, job_id, a, b, files.partial_stats(res))
    if count is None:
        return "duplicate"
    if count.last:
        send(MC_AGGREGATE, [job_id])
    return "counted"


def aggregate(engine: Engine, settings: Settings, job_id: int,
              heart: Heartbeat | None = None) -> str:
    """Merge the parts of a fully counted campaign, store the result once, end the parent.
    The aggregation claims its own attempt and beats: a lost one re-runs from the stored
    parts (``worker.campaign_reaper`` sends it again)."""
    parent = mc.load_parent(engine, job_id)
    reason = _stop_reason(parent)
    if reason == "cancelled":
        mc.end(engine, job_id, JobState.cancelled, "cancelled")
    if reason is not None:
        return reason
    with Session(engine) as db:
        chunks = db.exec(select(McChunk.a, McChunk.b, McChunk.done).where(
            McChunk.job_id == job_id).order_by(McChunk.a)).all()
    if not chunks or not all(done for _, _, done in chunks):
        return "not ready"
    attempt = mc.claim_aggregate(engine, job_id, settings.heartbeat_timeout_s,
                                 settings.max_attempts)
    if attempt is None:
        return "duplicate"
    with _heart(heart, settings).beating(aggregate_target(job_id, attempt)):
        return _merge(engine, settings, parent, job_id, [(a, b) for a, b, _ in chunks])


def _merge(engine: Engine, settings: Settings, parent: mc.Parent, job_id: int,
           chunks: list[tuple[int, int]]) -> str:
    from engine import merge_chunks as merge
    from engine.spec import scenario_from_dict

    n = int(parent.options["samples"])
    mc.touch(engine, job_id, message=f"merging {n} samples")
    try:
        scn = scenario_from_dict(parent.content)
        out_dir = mc.job_dir(settings, parent, job_id)
        parts = [files.load_part(files.chunk_dir(out_dir, a, b), scn) for a, b in chunks]
        output = files.write_campaign(merge(parts, "fixed"), out_dir)
        store_result(engine, settings, job_id, output)
    except Exception as err:
        return mc.fail(engine, job_id, "aggregation", err)
    state, message = final_state(output.summary)
    mc.end(engine, job_id, state, f"{message.replace('done', f'done: {n} samples', 1)}",
           progress=1.0)
    return state.value


def _heart(heart: Heartbeat | None, settings: Settings) -> Heartbeat:
    return heart or shared_heartbeat(settings.database_url, settings.heartbeat_interval_s)
