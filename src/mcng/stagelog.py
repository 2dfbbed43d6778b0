"""A stage's log file that also receives the traceback of whatever made the stage fail.

Snakemake shows a failed script's traceback on its own terminal only; the stage's log under
``logs/`` would stay empty, and on a cluster the terminal output is in yet another file.
Every workflow script therefore opens its log with :func:`stage_log`.

A stage that succeeds ends its log with what its process used (:func:`resources_line`): CPU
time and peak memory from the operating system's accounting of the whole process, Python's
start-up and the imports included.  Snakemake's ``benchmark:`` files sample a job once a second
at first, so they miss up to a second of CPU time and any shorter peak of memory in every job;
most of this workflow's jobs take a few seconds.  :func:`read_resources` reads the line back.
"""

from __future__ import annotations

import contextlib
import os
import re
import resource
import sys
import traceback
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

_DONE = "stage done:"
_DONE_PATTERN = re.compile(
    rf"^{_DONE} (?P<cpu>[0-9.]+) CPU s \(user (?P<user>[0-9.]+), system (?P<system>[0-9.]+)\)"
    r", peak memory (?P<rss>[0-9.]+) MB", re.MULTILINE)
# ru_maxrss is in kilobytes on Linux, in bytes on macOS.
_MAXRSS_PER_MB = 1024.0 ** 2 if sys.platform == "darwin" else 1024.0


@dataclass(frozen=True)
class StageResources:
    """What a stage's process used: CPU seconds (user, system, both) and peak memory (MB)."""

    user_s: float
    system_s: float
    peak_mb: float

    @property
    def cpu_s(self) -> float:
        return self.user_s + self.system_s


def current_resources() -> StageResources:
    """This process's CPU time so far and its peak resident memory."""
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return StageResources(usage.ru_utime, usage.ru_stime, usage.ru_maxrss / _MAXRSS_PER_MB)


def resources_line(used: StageResources) -> str:
    """The last line of a successful stage's log."""
    return (f"{_DONE} {used.cpu_s:.2f} CPU s (user {used.user_s:.2f}, system "
            f"{used.system_s:.2f}), peak memory {used.peak_mb:.1f} MB, for the whole process "
            "(Python's start-up and the imports included)\n")


def read_resources(path: str | os.PathLike[str]) -> StageResources | None:
    """What the stage whose log is ``path`` used, or None if it did not finish."""
    found = _DONE_PATTERN.search(Path(path).read_text(encoding="utf-8"))
    if found is None:
        return None
    return StageResources(float(found["user"]), float(found["system"]), float(found["rss"]))


@contextlib.contextmanager
def stage_log(path: str | os.PathLike[str]) -> Iterator[TextIO]:
    """Open ``path`` for writing; an exception leaving the block is logged, then re-raised.

    On success the log ends with :func:`resources_line`.
    """
    with open(path, "w", encoding="utf-8") as log:
        try:
            yield log
        except BaseException:
            log.write(f"\nstage failed:\n{traceback.format_exc()}")
            log.flush()
            raise
        log.write(resources_line(current_resources()))
