"""Workflow tests: Snakemake runs on the small config, in throw-away copies of the repository.

The workspaces come from tests/workspace.py (shared with the SLURM test): copies of the tracked
files that import the library from their own src/, so the tests never touch the developer's own
data/ or reports/ and what runs is the code under test.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest
from workspace import SMALL, make_workspace, workflow_env


def snakemake(workspace: Path, *args: str, check: bool = True,
              timeout: float = 600) -> subprocess.CompletedProcess[str]:
    """Run Snakemake in ``workspace`` with the small config and return the finished process."""
    command = [sys.executable, "-m", "snakemake", *SMALL, *args]
    result = subprocess.run(command, cwd=workspace, env=workflow_env(workspace),
                            capture_output=True, text=True, timeout=timeout)
    if check and result.returncode != 0:
        raise AssertionError(f"{' '.join(command)} failed ({result.returncode}):\n"
                             f"{result.stdout[-4000:]}\n{result.stderr[-8000:]}")
    return result


def snakemake_popen(workspace: Path, *args: str,
                    new_session: bool = False) -> subprocess.Popen[str]:
    """Start Snakemake in ``workspace``; ``new_session`` lets a test signal it and its jobs."""
    command = [sys.executable, "-m", "snakemake", *SMALL, *args]
    return subprocess.Popen(command, cwd=workspace, env=workflow_env(workspace),
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=new_session)


@pytest.fixture(scope="session")
def small_run(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """A workspace in which the whole small pipeline has run once with -j2 (read-only!)."""
    workspace = make_workspace(tmp_path_factory.mktemp("small_run"))
    snakemake(workspace, "-j2")
    yield workspace


@pytest.fixture
def copy_of_small_run(small_run: Path, tmp_path: Path) -> Path:
    """A private copy of the finished small run, for tests that change or rerun things."""
    destination = tmp_path / "workspace"
    shutil.copytree(small_run, destination, symlinks=True)
    return destination
