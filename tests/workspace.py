"""Throw-away workspaces: copies of the repository in which a test may run Snakemake.

A workspace is a copy of the tracked files (plus any new, unignored ones), so tests never touch
the developer's own data/ or reports/.  The library is imported from the copy's src/ (via
PYTHONPATH) so that what runs is the code under test.

Shared by the workflow tests (tests/workflow/, through tests/snakemake_runs.py) and the SLURM test
(tests/slurm/run_slurm_test.sh), which is bash and uses the command line:

    python tests/workspace.py make DEST              # create the workspace DEST
    python tests/workspace.py run DEST CMD [ARG...]  # run CMD in DEST with workflow_env(DEST)
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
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


def main(argv: list[str]) -> int:
    usage = f"usage: {Path(__file__).name} make DEST | run DEST CMD [ARG...]"
    if len(argv) >= 2 and argv[0] == "make":
        destination = Path(argv[1]).resolve()
        destination.mkdir(parents=True, exist_ok=True)
        make_workspace(destination)
        return 0
    if len(argv) >= 3 and argv[0] == "run":
        workspace = Path(argv[1]).resolve()
        os.chdir(workspace)
        # exec, not a child: signals (e.g. the SLURM test's timeout) reach the command itself.
        os.execvpe(argv[2], argv[2:], workflow_env(workspace))
    print(usage, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
