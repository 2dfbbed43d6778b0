"""Workflow tests: Snakemake runs on the small config, in throw-away copies of the repository.

Each workspace is a copy of the tracked files (plus any new, unignored ones), so the tests never
touch the developer's own data/ or reports/.  The library is imported from the copy's src/ (via
PYTHONPATH) so that what runs is the code under test.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SMALL = ["--configfile", "config/small.yaml"]


def repository_files() -> list[str]:
    listed = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard"],
        cwd=REPO, check=True, capture_output=True, text=True,
    ).stdout.splitlines()
    return [name for name in listed if (REPO / name).exists()]


def make_workspace(destination: Path) -> Path:
    """Copy the repository's files (not its outputs) to ``destination``."""
    for name in repository_files():
        target = destination / name
        target.parent.mkdir(parents=True, exist_ok=True)
        source = REPO / name
        if source.is_symlink():
            target.symlink_to(os.readlink(source))
        else:
            shutil.copy2(source, target)
    return destination


def workflow_env(workspace: Path) -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(workspace / "src") + os.pathsep + env.get("PYTHONPATH", "")
    # Compiled kernels are cached once per test session, not once per workspace.
    env.setdefault("NUMBA_CACHE_DIR", str(REPO / ".numba_cache"))
    return env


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


def snakemake_popen(workspace: Path, *args: str) -> subprocess.Popen[str]:
    command = [sys.executable, "-m", "snakemake", *SMALL, *args]
    return subprocess.Popen(command, cwd=workspace, env=workflow_env(workspace),
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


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
