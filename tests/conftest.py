"""Shared test set-up.

tests/ is importable, so test modules can share data such as bad_configs; and the small
pipeline's run, which the workflow tests and the SLURM test (its local side) share, is made at
most once per session.  The workspaces come from tests/workspace.py: copies of the tracked files
that import the library from their own src/, so the tests never touch the developer's own data/
or reports/ and what runs is the code under test.

The SLURM test's run mostly waits, so it runs beside the workflow tests: it starts with the
first test that uses the small run, and the SLURM test, moved to the end, collects it: the
suite then takes roughly the SLURM run's time less.
"""

from __future__ import annotations

import os
import shutil
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

from background import BackgroundCommand
from slurm_run import skip_reason, start_slurm_run
from snakemake_runs import snakemake
from workspace import REPO, make_workspace

# numba's cache in one place for this session's own tests and the workspaces' runs
# (tests/workspace.py): each kernel is compiled once.
os.environ.setdefault("NUMBA_CACHE_DIR", str(REPO / ".numba_cache"))

# Whether this session runs the SLURM test (selected, and SLURM can be brought up here).
SLURM_SELECTED = pytest.StashKey[bool]()


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """The SLURM test last, so that the tests before it run while its run waits."""
    slurm = [item for item in items if item.get_closest_marker("slurm") is not None]
    items[:] = [item for item in items if item.get_closest_marker("slurm") is None] + slurm
    config.stash[SLURM_SELECTED] = bool(slurm) and skip_reason() is None


@pytest.fixture(scope="session")
def small_run(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """A workspace in which the whole small pipeline has run once with -j2 (read-only!)."""
    workspace = make_workspace(tmp_path_factory.mktemp("small_run"))
    snakemake(workspace, "-j2")
    yield workspace


@pytest.fixture(scope="session")
def slurm_run(small_run: Path) -> Iterator[BackgroundCommand]:
    """The SLURM test's run on the small run, started now and left to run in the background."""
    run = start_slurm_run(small_run)
    yield run
    run.stop()


@pytest.fixture(autouse=True)
def _slurm_run_beside_the_small_run_tests(request: pytest.FixtureRequest) -> None:
    # The first test that uses the small run starts the SLURM run (once: a session fixture).
    if request.config.stash.get(SLURM_SELECTED, False) and "small_run" in request.fixturenames:
        request.getfixturevalue("slurm_run")


@pytest.fixture
def copy_of_small_run(small_run: Path, tmp_path: Path) -> Path:
    """A private copy of the finished small run, for tests that change or rerun things."""
    destination = tmp_path / "workspace"
    shutil.copytree(small_run, destination, symlinks=True)
    return destination
