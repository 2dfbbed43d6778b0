"""One pending re-evaluation of Snakemake's job scheduler at a time.

Snakemake 9 rate-limits job submissions by default (``--max-jobs-per-timespan 100/1s``). With a
rate limiter, every pass of the scheduler's loop ends by starting a timer that wakes the loop
again one timespan later (``JobScheduler._schedule_reevalutation``, Snakemake's spelling) --
also a pass that a finished job set off while an earlier timer was still pending. Each timer's
pass starts the next one, so the timers never die out; each finished job can add one more, and
every pass re-reads the inputs of every ready job (``update_input_sizes``) and resets their
params. Measured here (Snakemake 9.27.1, the paper-scale sensitivity run, 510 jobs at ``-j2``):
42 timers alive after 249 finished jobs, so 42 passes a second, and the main process took 55 %
of a core while the jobs ran, over a quarter of this 2-core machine.

:func:`coalesce_reevaluations` makes the method start a timer only when none is pending: the
loop still wakes at most one timespan after any pass, so the rate limit holds as before. The
timer is a daemon thread, so it does not hold the process up after the run ends (Snakemake's
own timers do, for up to one timespan). Installed by ``workflow/rules/common.smk``; it
knows nothing of this workflow.
"""

from __future__ import annotations

import threading
from typing import Any

PATCHED = "_mcng_coalesced"


def coalesce_reevaluations(scheduler_class: Any = None) -> bool:
    """Replace ``scheduler_class._schedule_reevalutation`` (default: Snakemake's
    ``JobScheduler``) by one that keeps at most one re-evaluation timer pending.

    Returns whether the class has that method now patched; a Snakemake without it (renamed,
    or a scheduler without rate limiting) is left as it is.  Idempotent.
    """
    if scheduler_class is None:
        from snakemake.scheduling.job_scheduler import JobScheduler as scheduler_class
    original = getattr(scheduler_class, "_schedule_reevalutation", None)
    if original is None:
        return False
    if getattr(original, PATCHED, False):
        return True

    def schedule_one_reevaluation(self: Any, delay: float) -> None:
        if getattr(self, "_mcng_reevaluation_pending", False):
            return
        self._mcng_reevaluation_pending = True

        def wake() -> None:
            # Cleared before the wake-up, so the pass it starts arms the next timer.
            self._mcng_reevaluation_pending = False
            self._open_jobs.release()

        timer = threading.Timer(delay, wake)
        timer.daemon = True
        timer.start()

    setattr(schedule_one_reevaluation, PATCHED, True)
    schedule_one_reevaluation.__doc__ = original.__doc__
    scheduler_class._schedule_reevalutation = schedule_one_reevaluation
    return True
