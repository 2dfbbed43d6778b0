"""tests/background.py: the SLURM test's run goes on beside the other tests and is collected."""

from __future__ import annotations

import os
import time

from background import BackgroundCommand


def test_a_finished_command_gives_its_exit_status_output_and_its_own_duration():
    command = BackgroundCommand(["sh", "-c", "echo out; echo err >&2; exit 3"], os.environ)
    time.sleep(0.5)  # the session goes on; the command ended long before it is collected
    finished = command.wait(timeout=30)
    assert finished.returncode == 3
    assert finished.output.splitlines() == ["out", "err"]
    assert finished.elapsed < 0.4
    assert command.wait(timeout=30) is finished  # collected once


def test_a_command_that_runs_past_its_timeout_is_stopped_and_its_trap_runs():
    script = 'trap "echo cleaned up; exit 1" TERM; echo started; while :; do sleep 0.05; done'
    command = BackgroundCommand(["sh", "-c", script], os.environ)
    finished = command.wait(timeout=0.5)
    assert finished.returncode is None
    lines = finished.output.splitlines()  # between them, maybe the shell's note on its sleep
    assert (lines[0], lines[-1]) == ("started", "cleaned up")
    assert finished.elapsed >= 0.5


def test_stopping_at_the_end_of_the_session_ends_a_command_still_running():
    command = BackgroundCommand(["sleep", "60"], os.environ)
    start = time.monotonic()
    command.stop()
    assert time.monotonic() - start < 10
    assert command._process.poll() is not None
