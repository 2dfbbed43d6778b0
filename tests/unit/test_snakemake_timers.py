"""workflow/snakemake_timers.py: at most one pending re-evaluation of the scheduler."""

from __future__ import annotations

import importlib.util
import threading
import time
from pathlib import Path

import pytest
from workflow_modules import load_workflow_module

DELAY = 0.05


def load_module():
    return load_workflow_module("snakemake_timers")


class Scheduler:
    """The part of Snakemake's JobScheduler the fix touches: a semaphore the loop waits on, and
    the re-evaluation as Snakemake 9.27 writes it (a new timer for every call)."""

    def __init__(self) -> None:
        self._open_jobs = threading.Semaphore(0)

    def _schedule_reevalutation(self, delay: float) -> None:
        threading.Timer(delay, lambda: self._open_jobs.release()).start()


def wake_ups(scheduler: Scheduler, expected: int) -> int:
    """How many times the loop is woken: waits (up to seconds, for a loaded machine) for the
    ``expected`` wake-ups, then a few timer delays more for any further one."""
    count = 0
    while count < expected and scheduler._open_jobs.acquire(timeout=5.0):
        count += 1
    time.sleep(4 * DELAY)
    while scheduler._open_jobs.acquire(blocking=False):
        count += 1
    return count


@pytest.fixture
def patched():
    class Patched(Scheduler):
        pass

    assert load_module().coalesce_reevaluations(Patched)
    return Patched


def test_unpatched_every_call_arms_a_timer_of_its_own():
    """What the fix is for: passes set off while a timer is pending each add one."""
    scheduler = Scheduler()
    for _ in range(5):
        scheduler._schedule_reevalutation(DELAY)
    assert wake_ups(scheduler, expected=5) == 5


def test_calls_while_a_timer_is_pending_add_none(patched):
    scheduler = patched()
    for _ in range(5):
        scheduler._schedule_reevalutation(DELAY)
    assert wake_ups(scheduler, expected=1) == 1


def test_the_pass_a_timer_wakes_arms_the_next(patched):
    """The loop still wakes one timespan after every pass: the rate limit keeps working."""
    scheduler = patched()
    for _ in range(3):
        scheduler._schedule_reevalutation(DELAY)
        assert wake_ups(scheduler, expected=1) == 1


def test_its_timer_does_not_hold_the_process_at_exit(patched):
    scheduler = patched()
    before = set(threading.enumerate())
    scheduler._schedule_reevalutation(10.0)
    (timer,) = set(threading.enumerate()) - before
    assert timer.daemon


def test_patching_twice_keeps_one_wrapper(patched):
    method = patched._schedule_reevalutation
    assert load_module().coalesce_reevaluations(patched)
    assert patched._schedule_reevalutation is method


def test_a_scheduler_without_the_method_is_left_alone():
    class Other:
        pass

    assert not load_module().coalesce_reevaluations(Other)
    assert not hasattr(Other, "_schedule_reevalutation")


def test_the_installed_snakemake_has_what_the_fix_replaces():
    """Fails when Snakemake renames the method or the semaphore: then the fix is a no-op and
    should be reconsidered (or dropped, if Snakemake no longer multiplies its timers)."""
    from snakemake.scheduling.job_scheduler import JobScheduler

    assert callable(JobScheduler._schedule_reevalutation)
    source = Path(importlib.util.find_spec("snakemake.scheduling.job_scheduler").origin
                  ).read_text(encoding="utf-8")
    assert "self._open_jobs.release()" in source
    assert "self._schedule_reevalutation(self.job_rate_limiter.timespan)" in source
