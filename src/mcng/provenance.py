"""What produced a run: the code's version, the packages, the platform, and what every job
cost (from the rules' ``benchmark:`` files).  The report's provenance section shows them."""

from __future__ import annotations

import platform
import subprocess
from importlib import metadata
from pathlib import Path

import pandas as pd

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
    """Run time and peak memory of every job, from the rules' ``benchmark:`` files."""
    rows = []
    for path in sorted(Path(directory).rglob("*.tsv")):
        data = pd.read_csv(path, sep="\t")
        job = path.relative_to(directory).with_suffix("").as_posix()
        rows.append({"job": job, "seconds": float(data["s"].iloc[-1]),
                     "max_rss_mb": float(data["max_rss"].iloc[-1])
                     if "max_rss" in data else float("nan")})
    return pd.DataFrame(rows, columns=["job", "seconds", "max_rss_mb"])
