"""Workflow tests' fixtures: Snakemake runs on the small config, in throw-away copies of the
repository.

The workspaces come from tests/workspace.py (shared with the SLURM test): copies of the tracked
files that import the library from their own src/, so the tests never touch the developer's own
data/ or reports/ and what runs is the code under test.  The helpers that run Snakemake are in
tests/snakemake_runs.py.
"""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from pathlib import Path

import pytest
from snakemake_runs import snakemake
from workspace import make_workspace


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
