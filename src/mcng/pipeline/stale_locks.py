"""Lock files left by a run that was killed hard, told apart from a live run's.

A workflow manager's lock files (Snakemake's ``.snakemake/locks/``) name the files a run will
write, and nothing else: no process, no host.  A run removes them when it ends, also on Ctrl-C
or SIGTERM; a run killed hard (SIGKILL, the out-of-memory killer, a power cut) cannot, and every
later run refuses to start.  From the lock files alone nobody can tell whether their owner is
still running.

This module records the owner.  Every run registers an owner file, ``<pid>@<host>.owner``, and
holds an exclusive ``flock`` on it for as long as it lives.  The kernel drops that lock when the
process dies, however it dies, so an owner file whose lock can be taken belongs to a dead run.
The lock files are removed only when they have at least one registered owner, every registered
owner is dead, and every one was registered on this host (``flock`` is not coherent across
hosts on every shared file system, so a lock there proves nothing).  In every other case they
are left alone, and the run refuses as before.  Checking and registering happen under one
exclusive guard, so a run that starts during a check is either seen alive by it or registers
after it, before it can have written lock files of its own.
"""

from __future__ import annotations

import atexit
import errno
import fcntl
import os
import socket
from dataclasses import dataclass, field
from pathlib import Path

_SUFFIX = ".owner"
_GUARD = ".guard"


@dataclass
class Claim:
    """This process's registration as a run owner, and what its check of the lock files found."""

    owner_file: Path | None
    pid: int = field(default_factory=os.getpid)
    removed_locks: list[str] = field(default_factory=list)
    dead_owners: list[str] = field(default_factory=list)
    undecided: str = ""
    _fd: int | None = None

    def release(self) -> None:
        """Unregister: delete the owner file, then drop its lock (atexit does this at the end)."""
        if self._fd is None or os.getpid() != self.pid:
            return  # not registered, or a forked child: the registration is its parent's
        assert self.owner_file is not None
        self.owner_file.unlink(missing_ok=True)
        os.close(self._fd)
        self._fd = None


def _try_lock(fd: int) -> bool:
    """Take an exclusive lock without waiting; False if another process holds one."""
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        return False
    return True


def _owner_is_dead(path: Path) -> bool:
    """True if no live process holds ``path``'s lock; the dead owner's file is then deleted."""
    try:
        fd = os.open(path, os.O_RDONLY)
    except FileNotFoundError:
        return True
    try:
        if not _try_lock(fd):
            return False
        path.unlink(missing_ok=True)
        return True
    finally:
        os.close(fd)


def _lock_files(lock_dir: Path) -> list[Path]:
    return sorted(p for p in lock_dir.glob("*") if p.is_file()) if lock_dir.is_dir() else []


def _check(lock_dir: Path, owners_dir: Path, host: str, claim: Claim) -> None:
    """Remove the files in ``lock_dir`` if every owner on record is a dead one of this host."""
    alive, foreign = [], []
    for path in sorted(owners_dir.glob(f"*{_SUFFIX}")):
        owner = path.stem
        if owner.partition("@")[2] != host:
            foreign.append(owner)
        elif _owner_is_dead(path):
            claim.dead_owners.append(owner)
        else:
            alive.append(owner)
    locks = _lock_files(lock_dir)
    if not locks:
        return
    if alive:
        claim.undecided = f"held by a live run ({', '.join(alive)})"
    elif foreign:
        claim.undecided = (f"registered on another host ({', '.join(foreign)}), "
                           "whose liveness cannot be checked from here")
    elif not claim.dead_owners:
        claim.undecided = "without an owner on record"
    else:
        for path in locks:
            path.unlink(missing_ok=True)
        claim.removed_locks = [p.name for p in locks]


def claim_run(lock_dir: str | os.PathLike[str], owners_dir: str | os.PathLike[str],
              host: str | None = None) -> Claim:
    """Remove lock files left by dead runs, then register this process as a live owner.

    ``lock_dir`` holds the workflow manager's lock files, ``owners_dir`` the owner files (one
    directory per working directory).  The registration lasts until :meth:`Claim.release` or
    the end of the process.  Where the file system cannot ``flock``, nothing is removed or
    registered (``Claim.undecided`` says why) and the run proceeds as it would without us.
    """
    lock_dir, owners_dir = Path(lock_dir), Path(owners_dir)
    host = host if host is not None else socket.gethostname()
    if "@" in host or "/" in host:
        raise ValueError(f"host name {host!r} cannot be part of an owner file name")
    owners_dir.mkdir(parents=True, exist_ok=True)
    guard = os.open(owners_dir / _GUARD, os.O_RDWR | os.O_CREAT, 0o666)
    try:
        try:
            fcntl.flock(guard, fcntl.LOCK_EX)
        except OSError as error:
            if error.errno not in (errno.ENOLCK, errno.EOPNOTSUPP, errno.EINVAL):
                raise
            left = bool(_lock_files(lock_dir))
            return Claim(None, undecided=f"unchecked: no flock on this file system "
                                         f"({error.strerror})" if left else "")
        claim = Claim(owners_dir / f"{os.getpid()}@{host}{_SUFFIX}")
        _check(lock_dir, owners_dir, host, claim)
        fd = os.open(claim.owner_file, os.O_RDWR | os.O_CREAT, 0o666)
        if not _try_lock(fd):  # only a live process with our pid and host name could hold it
            os.close(fd)
            return Claim(None, undecided=f"unchecked: {claim.owner_file} is held elsewhere")
        claim._fd = fd
        atexit.register(claim.release)
        return claim
    finally:
        os.close(guard)  # drops the guard's lock
