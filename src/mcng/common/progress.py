"""Progress reporting for long loops, to a log file or a terminal.

A :class:`Progress` prints a line at most every ``interval`` seconds (and at the end): count,
percentage, rate and estimated time left.  Library code takes an optional ``progress``
argument; workflow scripts pass one writing to the rule's log, and a terminal user gets one on
standard error.
"""

from __future__ import annotations

import sys
import time
from typing import Protocol, TextIO


class ProgressLike(Protocol):
    """What a long loop of the library needs of a progress reporter (:class:`Progress` is
    one): ``update(done)`` with the number of items finished so far, ``close()`` at the end."""

    def update(self, done: int) -> None: ...

    def close(self) -> None: ...


class Progress:
    """Report ``done / total`` of a named task, throttled to one line per ``interval`` seconds."""

    def __init__(
        self,
        total: int,
        label: str,
        stream: TextIO | None = None,
        interval: float = 2.0,
    ) -> None:
        self.total = max(int(total), 1)
        self.label = label
        self.stream = stream if stream is not None else sys.stderr
        self.interval = interval
        self._start = time.monotonic()
        self._last = -float("inf")
        self._done = 0

    def update(self, done: int) -> None:
        """Record that ``done`` items are finished; print if the interval has passed."""
        self._done = done
        now = time.monotonic()
        if now - self._last >= self.interval or done >= self.total:
            self._last = now
            self._print(now)

    def advance(self, count: int = 1) -> None:
        """Record ``count`` more finished items."""
        self.update(self._done + count)

    def close(self) -> None:
        """Print the final line."""
        self._last = -float("inf")
        self.update(self._done)

    def _print(self, now: float) -> None:
        elapsed = now - self._start
        rate = self._done / elapsed if elapsed > 0 else 0.0
        left = (self.total - self._done) / rate if rate > 0 else float("nan")
        self.stream.write(
            f"[{self.label}] {self._done}/{self.total} ({100.0 * self._done / self.total:5.1f} %)"
            f" {rate:,.0f}/s, {elapsed:.1f} s elapsed, ~{left:.1f} s left\n"
        )
        self.stream.flush()
