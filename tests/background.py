"""A command run in the background of the test session, waited for by the test that checks it."""

from __future__ import annotations

import os
import signal
import subprocess
import tempfile
import threading
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass


@dataclass(frozen=True)
class Finished:
    """How a background command ended."""

    returncode: int | None  # None: it was stopped after the timeout
    output: str  # stdout and stderr, interleaved
    elapsed: float  # seconds from its start to its end


class BackgroundCommand:
    """``command`` started now in a session of its own; :meth:`wait` collects it.

    Its own session, so that stopping it (a timeout, or the end of the test session) signals
    the whole tree: a script's trap still runs its clean-up, and its children go too.  Its
    output goes to a file, not a pipe: nobody reads it until the end, and a full pipe would
    block the command.
    """

    def __init__(self, command: Sequence[str], env: Mapping[str, str]) -> None:
        self.started = time.monotonic()
        self._output = tempfile.TemporaryFile(mode="w+", encoding="utf-8")
        self._process = subprocess.Popen(list(command), stdin=subprocess.DEVNULL,
                                         stdout=self._output, stderr=subprocess.STDOUT,
                                         env=dict(env), start_new_session=True)
        self._ended: float | None = None
        # Notes when it ends, which may be long before anyone waits for it.
        self._watcher = threading.Thread(target=self._watch, daemon=True)
        self._watcher.start()
        self._finished: Finished | None = None

    def _watch(self) -> None:
        self._process.wait()
        self._ended = time.monotonic()

    def wait(self, timeout: float) -> Finished:
        """Wait until ``timeout`` seconds after the start; stop it with SIGTERM if it runs on."""
        if self._finished is None:
            self._watcher.join(timeout=max(timeout - (time.monotonic() - self.started), 0.0))
            returncode = self._process.returncode if self._ended is not None else None
            if returncode is None:
                self._stop()
            self._watcher.join()
            self._output.seek(0)
            self._finished = Finished(returncode, self._output.read(),
                                      (self._ended or time.monotonic()) - self.started)
            self._output.close()
        return self._finished

    def stop(self) -> None:
        """Stop it if it still runs (the session ends, e.g. after a failure elsewhere)."""
        if self._finished is None:
            if self._process.poll() is None:
                self._stop()
            self._output.close()

    def _stop(self) -> None:
        os.killpg(self._process.pid, signal.SIGTERM)
        try:
            self._process.wait(timeout=90)
        except subprocess.TimeoutExpired:
            os.killpg(self._process.pid, signal.SIGKILL)
            self._process.wait()
