"""A stage's log file that also receives the traceback of whatever made the stage fail.

Snakemake shows a failed script's traceback on its own terminal only; the stage's log under
``logs/`` would stay empty, and on a cluster the terminal output is in yet another file.
Every workflow script therefore opens its log with :func:`stage_log`, right after its imports.

A stage that succeeds ends its log with what its process used (:func:`resources_line`): its
CPU time, split at the moment the log was opened into the *start-up* before it (Python, the
stage's runner, the imports) and the stage's *work*, and its peak memory. These are the
operating system's account of the process. Snakemake's ``benchmark:`` files sample a job once a
second at first, so they miss up to a second of CPU time and any shorter peak of memory in
every job, and most of this workflow's jobs take a few seconds.  :func:`read_resources` reads
the line back.
"""

from __future__ import annotations

import contextlib
import os
import re
import resource
import traceback
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

_DONE = "stage done:"
_DONE_PATTERN = re.compile(
    rf"^{_DONE} (?P<cpu>[0-9.]+) CPU s, of which (?P<startup>[0-9.]+) before the stage began"
    r" .* peak memory (?P<peak>[0-9.]+) MB", re.MULTILINE)
_STATUS = Path("/proc/self/status")


@dataclass(frozen=True)
class StageResources:
    """What a stage's process used: CPU seconds in all and before the stage began, peak MB."""

    cpu_s: float
    startup_s: float
    peak_mb: float

    @property
    def work_s(self) -> float:
        """CPU seconds from the stage's start to its end."""
        return self.cpu_s - self.startup_s


def process_cpu_seconds() -> float:
    """User and system CPU time of this process so far, all its threads."""
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def peak_memory_mb() -> float:
    """This process's peak resident memory (MB).

    Linux's ``VmHWM``: ``getrusage``'s ``ru_maxrss`` keeps the peak of the process before its
    ``exec``, so a job forked by a 200 MB Snakemake would report at least 200 MB.  Elsewhere,
    ``ru_maxrss`` is what there is (bytes on macOS).
    """
    with contextlib.suppress(OSError):
        for line in _STATUS.read_text(encoding="ascii").splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0  # kB
    maxrss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return maxrss / 1024.0 ** 2 if os.uname().sysname == "Darwin" else maxrss / 1024.0


def resources_line(used: StageResources) -> str:
    """The last line of a successful stage's log."""
    return (f"{_DONE} {used.cpu_s:.2f} CPU s, of which {used.startup_s:.2f} before the stage "
            f"began (Python, the stage's runner, the imports) and {used.work_s:.2f} "
            f"its work; peak memory {used.peak_mb:.1f} MB\n")


def read_resources(path: str | os.PathLike[str]) -> StageResources | None:
    """What the stage whose log is ``path`` used, or None if it did not finish."""
    found = _DONE_PATTERN.search(Path(path).read_text(encoding="utf-8"))
    if found is None:
        return None
    return StageResources(float(found["cpu"]), float(found["startup"]), float(found["peak"]))


@contextlib.contextmanager
def stage_log(path: str | os.PathLike[str]) -> Iterator[TextIO]:
    """Open ``path`` for writing; an exception leaving the block is logged, then re-raised.

    On success the log ends with :func:`resources_line`, the stage's start taken as now.
    """
    startup = process_cpu_seconds()
    with open(path, "w", encoding="utf-8") as log:
        try:
            yield log
        except BaseException:
            log.write(f"\nstage failed:\n{traceback.format_exc()}")
            log.flush()
            raise
        log.write(resources_line(StageResources(process_cpu_seconds(), startup,
                                                peak_memory_mb())))
