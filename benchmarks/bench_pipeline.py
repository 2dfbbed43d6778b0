"""Benchmark: the whole pipeline from a clean checkout, with each stage's time and memory.

    python benchmarks/bench_pipeline.py              # one seed, then the whole default run
    python benchmarks/bench_pipeline.py --only full  # just the whole default run

Each run starts from a fresh ``git clone`` of this repository's HEAD (so uncommitted edits are
not measured) and runs ``snakemake -j2`` on the default config; the single-seed run adds
``config/single-seed.yaml`` (seeds: [0]).  Per stage it prints the number of jobs, the total
and the largest job time and the largest peak memory, from the rules' ``benchmark:`` files,
and then the figures
against the goals (paper-scale single seed under 60 s, the whole default run under 5 minutes,
no job above 1 GB).  It prints; it asserts nothing.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd

REPO = Path(__file__).resolve().parents[1]
# name: (extra snakemake arguments, wall-time goal in seconds)
RUNS = {"single": (["--configfile", "config/single-seed.yaml"], 60.0), "full": ([], 300.0)}
TITLES = {"single": "paper-scale single seed", "full": "whole default run"}
MEMORY_GOAL_MB = 1000.0


def clean_checkout(destination: Path) -> Path:
    subprocess.run(["git", "clone", "-q", str(REPO), str(destination)], check=True)
    return destination


def run_pipeline(workspace: Path, extra: list[str]) -> float:
    """Wall time (s) of ``snakemake -j2`` in ``workspace``."""
    command = [sys.executable, "-m", "snakemake", "-j2", *extra]
    start = time.perf_counter()
    finished = subprocess.run(command, cwd=workspace, capture_output=True, text=True,
                              env={**os.environ, "PYTHONPATH": str(workspace / "src")})
    wall = time.perf_counter() - start
    if finished.returncode != 0:
        sys.exit(f"{' '.join(command)} failed:\n{finished.stderr[-3000:]}")
    return wall


def stage_table(workspace: Path) -> pd.DataFrame:
    """Per rule: jobs, total and largest job time (s), largest peak memory (MB)."""
    rows = []
    root = workspace / "logs" / "benchmarks"
    for path in sorted(root.rglob("*.tsv")):
        data = pd.read_csv(path, sep="\t")
        rule = path.relative_to(root).parts[0].removesuffix(".tsv")
        rows.append({"rule": rule, "s": data["s"].iloc[-1], "max_rss": data["max_rss"].iloc[-1]})
    jobs = pd.DataFrame(rows)
    return (jobs.groupby("rule", sort=False)
            .agg(jobs=("s", "size"), total_s=("s", "sum"), max_job_s=("s", "max"),
                 max_rss_mb=("max_rss", "max"))
            .sort_values("total_s", ascending=False))


def report(name: str, wall: float, stages: pd.DataFrame) -> None:
    print(f"\n== {TITLES[name]}: {wall:.1f} s wall on {os.cpu_count()} cores")
    print(stages.to_string(float_format=lambda v: f"{v:8.2f}"))
    job_time = stages["total_s"].sum()
    peak = stages["max_rss_mb"].max()
    print(f"job time {job_time:.1f} s in {int(stages['jobs'].sum())} jobs "
          f"(ratio to wall {job_time / wall:.2f}: the parallelism -j2 achieved)")
    goal = RUNS[name][1]
    wall_verdict = "met" if wall < goal else "MISSED"
    memory_verdict = "met" if peak < MEMORY_GOAL_MB else "MISSED"
    print(f"goal {TITLES[name]} < {goal:.0f} s: {wall_verdict} ({wall:.1f} s); every job < "
          f"{MEMORY_GOAL_MB:.0f} MB: {memory_verdict} (largest {peak:.0f} MB)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", choices=("single", "full"), help="run just one of the two")
    args = parser.parse_args()
    for name, (extra, _) in RUNS.items():
        if args.only and name != args.only:
            continue
        with tempfile.TemporaryDirectory(prefix="mcng-bench-") as tmp:
            workspace = clean_checkout(Path(tmp) / "mcng")
            wall = run_pipeline(workspace, extra)
            report(name, wall, stage_table(workspace))


if __name__ == "__main__":
    main()
