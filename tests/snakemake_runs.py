"""Running Snakemake on the small config in a workspace (tests/workspace.py), for the tests.

A plain module, so that the workflow tests import these helpers by name rather than from a
``conftest.py`` (which pytest loads by itself, and which is not meant to be imported).
"""

from __future__ import annotations

import contextlib
import re
import signal
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

from workspace import SMALL, workflow_env


def snakemake(workspace: Path, *args: str, check: bool = True, timeout: float = 600,
              env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    """Run Snakemake in ``workspace`` with the small config and return the finished process;
    ``env`` adds to (or overrides) the workspace's environment."""
    command = [sys.executable, "-m", "snakemake", *SMALL, *args]
    result = subprocess.run(command, cwd=workspace, env={**workflow_env(workspace), **(env or {})},
                            capture_output=True, text=True, timeout=timeout)
    if check and result.returncode != 0:
        raise AssertionError(f"{' '.join(command)} failed ({result.returncode}):\n"
                             f"{result.stdout[-4000:]}\n{result.stderr[-8000:]}")
    return result


@contextlib.contextmanager
def _interruptible_children() -> Iterator[None]:
    """Children started in the block take SIGINT as a Ctrl-C, however the tests were started.

    A shell starts a background command (``cmd &``) with SIGINT ignored, its children inherit
    that, and Python then installs no handler: a test's SIGINT would be ignored by Snakemake
    and the run would go on to the end.  ``exec`` keeps an ignored signal ignored but resets a
    handled one to the default, so a handler here, for the moment of the start, is enough.
    """
    if signal.getsignal(signal.SIGINT) is not signal.SIG_IGN:
        yield
        return
    signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, signal.SIG_IGN)


def snakemake_popen(workspace: Path, *args: str,
                    new_session: bool = False) -> subprocess.Popen[str]:
    """Start Snakemake in ``workspace``; ``new_session`` lets a test signal it and its jobs."""
    command = [sys.executable, "-m", "snakemake", *SMALL, *args]
    with _interruptible_children():
        return subprocess.Popen(command, cwd=workspace, env=workflow_env(workspace),
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                start_new_session=new_session)


def planned_jobs(workspace: Path, *args: str) -> list[tuple[str, str]]:
    """(rule, wildcards) of every job a dry run plans."""
    output = snakemake(workspace, "-n", *args).stdout
    jobs = []
    for block in re.split(r"\n(?=(?:local)?rule \w+:)", output):
        match = re.match(r"(?:local)?rule (\w+):", block.strip())
        if match:
            wildcards = re.search(r"wildcards: (.*)", block)
            jobs.append((match.group(1), wildcards.group(1).strip() if wildcards else ""))
    return sorted(jobs)
