"""What produced a run: the code's version, the packages, the platform, and what every job
cost (its wall time from the rules' ``benchmark:`` files; its CPU time and peak memory from
the line its log ends with, :mod:`mcng.pipeline.stagelog`).  The report's provenance section shows
them."""

from __future__ import annotations

import platform
import subprocess
from importlib import metadata
from pathlib import Path

import pandas as pd

from mcng.pipeline.stagelog import read_resources

PACKAGES = ("numpy", "scipy", "pymunk", "opencv-python-headless", "pandas", "matplotlib",
            "numba", "gymnasium", "jinja2", "snakemake", "mcng")


def code_version(repository: Path | None) -> str:
    """``git describe`` of the checkout (``-dirty`` with uncommitted changes), or why not."""
    if repository is None:
        return "unknown"
    try:
        described = subprocess.run(["git", "describe", "--always", "--dirty", "--abbrev=12"],
                                   cwd=repository, capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return "unknown (git not available)"
    return described.stdout.strip() or "unknown (not a git checkout)"


def package_versions() -> dict[str, str]:
    """Python's version and every package of :data:`PACKAGES` that is installed."""
    versions = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions


def platform_name() -> str:
    return platform.platform()


def benchmark_frame(directory: Path) -> pd.DataFrame:
    """Wall time, CPU time and peak memory of every job.

    The wall time is the ``benchmark:`` file's (``directory``, i.e. ``logs/benchmarks``); CPU
    time and peak memory come from the job's log beside it (``logs/<the same path>.log``),
    which has the process's exact account.  Snakemake samples a job once a second at first, so
    for a job of a few seconds its file misses up to a second of CPU time and any shorter peak
    of memory; a log without the account (a run before it existed) leaves the CPU time empty
    and keeps the file's sampled peak.
    """
    directory = Path(directory)
    rows = []
    for path in sorted(directory.rglob("*.tsv")):
        data = pd.read_csv(path, sep="\t")
        relative = path.relative_to(directory)
        log = directory.parent / relative.with_suffix(".log")
        used = read_resources(log) if log.is_file() else None
        sampled_peak = float(data["max_rss"].iloc[-1]) if "max_rss" in data else float("nan")
        rows.append({"job": relative.with_suffix("").as_posix(),
                     "seconds": float(data["s"].iloc[-1]),
                     "cpu_seconds": used.cpu_s if used else float("nan"),
                     "max_rss_mb": used.peak_mb if used else sampled_peak})
    return pd.DataFrame(rows, columns=["job", "seconds", "cpu_seconds", "max_rss_mb"])
