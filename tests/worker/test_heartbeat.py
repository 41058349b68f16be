"""The heartbeat process beats a claimed attempt whatever its parent does, stops beating an
attempt that lost its job, and ends with its parent."""

from __future__ import annotations

import ctypes
import os
import signal
import subprocess
import sys
import time

from sqlmodel import Session

from storage.models import Job
from support.accounts import make_member
from support.jobs import make_job
from support.live import wait_for
from support.scenarios import small
from worker import lifecycle
from worker.beats import job_target
from worker.heartbeat import Heartbeat


def _heartbeat_at(engine, job_id):
    with Session(engine) as db:
        return db.get(Job, job_id).heartbeat_at


def test_beats_while_the_parent_holds_the_gil(fs_settings, engine_of):
    """A native call that holds the GIL (here libc's sleep through ctypes.PyDLL, which keeps
    the GIL, as CasADi's calls do) stops every thread of the process, a heartbeat thread
    included; the heartbeat process beats on."""
    engine = engine_of(fs_settings)
    job_id = make_job(engine, make_member(engine).team_id, small())
    attempt = lifecycle.claim(engine, job_id, 5.0, 3)
    heart = Heartbeat(fs_settings.database_url, 0.2)
    try:
        heart.start()
        with heart.beating(job_target(job_id, attempt)):
            first = wait_for(lambda: _heartbeat_at(engine, job_id), 30, "a first beat")
            time.sleep(0.5)
            before = _heartbeat_at(engine, job_id)
            ctypes.PyDLL(None).sleep(3)  # 3 s with the GIL held
            held = _heartbeat_at(engine, job_id)
        assert (held - before).total_seconds() > 2.0, (first, before, held)
        # an attempt that lost its job is not beaten any more
        with Session(engine) as db:
            db.get(Job, job_id).attempts = attempt + 1
            db.commit()
        with heart.beating(job_target(job_id, attempt)):
            lost = _heartbeat_at(engine, job_id)
            time.sleep(1.0)
            assert _heartbeat_at(engine, job_id) == lost
    finally:
        heart.close()


def test_the_child_ends_with_its_parent(fs_settings, tmp_path):
    """kill -9 of the parent closes the child's stdin: the child exits, nothing outlives it."""
    code = ("import sys, time; from worker.heartbeat import Heartbeat; "
            f"h = Heartbeat({fs_settings.database_url!r}, 0.2); h.start(); "
            "print(h._proc.pid, flush=True); time.sleep(60)")
    parent = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE)
    try:
        child = int(parent.stdout.readline())
        os.kill(child, 0)  # alive
        parent.send_signal(signal.SIGKILL)
        parent.wait(10)

        def gone():
            try:
                os.kill(child, 0)
            except ProcessLookupError:
                return True
            with open(f"/proc/{child}/stat") as f:  # a zombie of init's is gone too
                return f.read().split()[2] == "Z"

        wait_for(gone, 10, "the heartbeat process to end")
    finally:
        if parent.poll() is None:
            parent.kill()
