"""Shared test set-up.

tests/ is importable, so test modules can share data such as bad_configs; and the small
pipeline's run, which the workflow tests and the SLURM test (its local side) share, is made at
most once per session.  The workspaces come from tests/workspace.py: copies of the tracked files
that import the library from their own src/, so the tests never touch the developer's own data/
or reports/ and what runs is the code under test.
"""

from __future__ import annotations

import shutil
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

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
