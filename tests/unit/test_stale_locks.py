"""Lock files of a dead run are removed; a live run's, or one we cannot check, are left alone."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
from pathlib import Path

import pytest

from mcng.pipeline.stale_locks import claim_run

SRC = Path(__file__).resolve().parents[2] / "src"

# A stand-in for a Snakemake run: registers, writes a lock file, says so, waits for stdin.
RUN = """
import sys
from pathlib import Path
from mcng.pipeline.stale_locks import claim_run
locks, owners = Path(sys.argv[1]), Path(sys.argv[2])
claim = claim_run(locks, owners)
locks.mkdir(exist_ok=True)
(locks / "0.output.lock").write_text("reports/report.html\\n")
print(claim.owner_file.stem, flush=True)
sys.stdin.read()
"""


@pytest.fixture
def dirs(tmp_path: Path) -> tuple[Path, Path]:
    return tmp_path / "locks", tmp_path / "owners"


def start_run(dirs: tuple[Path, Path]) -> tuple[subprocess.Popen[str], str]:
    env = dict(os.environ, PYTHONPATH=str(SRC))
    process = subprocess.Popen([sys.executable, "-c", RUN, *map(str, dirs)], env=env, text=True,
                               stdin=subprocess.PIPE, stdout=subprocess.PIPE)
    owner = process.stdout.readline().strip()
    assert owner == f"{process.pid}@{socket.gethostname()}", owner
    return process, owner


def test_the_locks_of_a_run_killed_hard_are_removed_with_its_record(dirs):
    locks, owners = dirs
    process, owner = start_run(dirs)
    process.send_signal(signal.SIGKILL)
    process.wait()
    assert (owners / f"{owner}.owner").exists(), "SIGKILL cannot clean up"

    claim = claim_run(locks, owners)
    try:
        assert claim.removed_locks == ["0.output.lock"]
        assert claim.dead_owners == [owner]
        assert not claim.undecided
        assert list(locks.iterdir()) == []
        assert sorted(p.name for p in owners.glob("*.owner")) == [claim.owner_file.name]
    finally:
        claim.release()
    assert not claim.owner_file.exists()


def test_the_locks_of_a_live_run_are_left_in_place(dirs):
    locks, owners = dirs
    process, owner = start_run(dirs)
    try:
        claim = claim_run(locks, owners)
        claim.release()
        assert claim.removed_locks == []
        assert claim.undecided == f"held by a live run ({owner})"
        assert (locks / "0.output.lock").exists()
        assert (owners / f"{owner}.owner").exists()
    finally:
        process.communicate("")  # a normal end unregisters
    assert process.returncode == 0
    assert not (owners / f"{owner}.owner").exists()


def test_an_owner_on_another_host_is_never_taken_for_dead(dirs):
    locks, owners = dirs
    process, owner = start_run(dirs)
    process.send_signal(signal.SIGKILL)
    process.wait()
    # The same dead run, as seen from another machine sharing the directory.
    claim = claim_run(locks, owners, host="elsewhere")
    claim.release()
    assert claim.removed_locks == [] and claim.dead_owners == []
    assert claim.undecided.startswith(f"registered on another host ({owner})")
    assert (locks / "0.output.lock").exists() and (owners / f"{owner}.owner").exists()


def test_locks_without_an_owner_on_record_are_left_in_place(dirs):
    locks, owners = dirs
    locks.mkdir()
    (locks / "0.input.lock").write_text("data/raw/seed0/random_walk.npz\n")
    claim = claim_run(locks, owners)
    claim.release()
    assert claim.removed_locks == [] and claim.undecided == "without an owner on record"
    assert (locks / "0.input.lock").exists()


def test_without_locks_a_run_only_registers(dirs):
    locks, owners = dirs
    claim = claim_run(locks, owners)
    assert claim.owner_file == owners / f"{os.getpid()}@{socket.gethostname()}.owner"
    assert claim.owner_file.exists() and not claim.undecided and not claim.removed_locks
    claim.release()
    claim.release()  # idempotent, as atexit calls it again
    assert not claim.owner_file.exists()


def test_a_host_name_that_cannot_be_part_of_a_file_name_is_refused(dirs):
    with pytest.raises(ValueError, match="a@b"):
        claim_run(*dirs, host="a@b")
