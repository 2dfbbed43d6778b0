"""Benchmark: the whole pipeline from a clean checkout, each stage's start-up, work and memory.

    python benchmarks/bench_pipeline.py              # one seed, the default run, ten seeds
    python benchmarks/bench_pipeline.py --only ten   # just the ten-seed run

Each run starts from a fresh ``git clone`` of this repository's HEAD (so uncommitted edits are
not measured) and runs ``snakemake -j2`` on the default config; the single-seed run adds
``config/single-seed.yaml`` (seeds: [0]), the ten-seed run ``--config seeds=[0..9]``.  Per
stage it prints the number of jobs, the total, mean and largest job time and the largest peak
memory, from the rules' ``benchmark:`` files (wall ``s`` and ``cpu_time``); and the stage's
*start-up*, measured apart in a fresh interpreter in the same workspace (median of three, CPU
seconds of the child, so that a machine loaded by others inflates it less than wall time):
starting Python, the imports of Snakemake's script preamble and the script's own imports —
what a job spends before its first line of work.  *Work* is the mean job CPU time minus the
start-up.  Then the figures against the
goals (ten seeds <= 90 s, a single seed <= 20 s, every job <= 1 GB, start-up <= 0.5 s for the
compute stages).  It prints; it asserts nothing.
"""

from __future__ import annotations

import argparse
import ast
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd

REPO = Path(__file__).resolve().parents[1]
# name: (extra snakemake arguments, wall-time goal in seconds)
RUNS = {"single": (["--configfile", "config/single-seed.yaml"], 20.0), "full": ([], 90.0),
        "ten": (["--config", "seeds=[0,1,2,3,4,5,6,7,8,9]"], 90.0)}
TITLES = {"single": "paper-scale single seed", "full": "whole default run (5 seeds)",
          "ten": "default run with ten seeds"}
MEMORY_GOAL_MB = 1000.0
STARTUP_GOAL_S = 0.5
# The stages that compute (the others plot, test or write the report).
COMPUTE_STAGES = ("collect", "dimension", "train_gas", "train_sensorimotor", "trials",
                  "magnification_check")
# What Snakemake's preamble of a ``script:`` job imports before the script runs.
PREAMBLE = "import pickle\nfrom snakemake import script"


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
        rows.append({"rule": rule, "s": data["s"].iloc[-1], "cpu": data["cpu_time"].iloc[-1],
                     "max_rss": data["max_rss"].iloc[-1]})
    jobs = pd.DataFrame(rows)
    return (jobs.groupby("rule", sort=False)
            .agg(jobs=("s", "size"), total_s=("s", "sum"), max_job_s=("s", "max"),
                 mean_cpu_s=("cpu", "mean"), max_rss_mb=("max_rss", "max"))
            .sort_values("total_s", ascending=False))


def script_imports(script: Path) -> str:
    """The top-level import statements of a workflow script, as code."""
    tree = ast.parse(script.read_text(encoding="utf-8"))
    return "\n".join(ast.unparse(node) for node in tree.body
                     if isinstance(node, ast.Import | ast.ImportFrom))


def startup_seconds(workspace: Path, rule: str, repeats: int = 3) -> float:
    """Median CPU time of a fresh interpreter doing what a job of ``rule`` does before work."""
    script = workspace / "workflow" / "scripts" / f"{rule}.py"
    if not script.exists():
        return float("nan")
    command = [sys.executable, "-c", f"{PREAMBLE}\n{script_imports(script)}"]
    environment = {**os.environ, "PYTHONPATH": str(workspace / "src")}
    times = []
    for _ in range(repeats):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        subprocess.run(command, cwd=workspace, check=True, env=environment)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        times.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return statistics.median(times)


def add_startup(workspace: Path, stages: pd.DataFrame) -> pd.DataFrame:
    stages = stages.copy()
    stages["startup_cpu_s"] = [startup_seconds(workspace, rule) for rule in stages.index]
    stages["work_cpu_s"] = stages["mean_cpu_s"] - stages["startup_cpu_s"]
    return stages


def report(name: str, wall: float, stages: pd.DataFrame) -> None:
    print(f"\n== {TITLES[name]}: {wall:.1f} s wall on {os.cpu_count()} cores "
          f"(load average before the run: {os.getloadavg()[0]:.1f})")
    print(stages.to_string(float_format=lambda v: f"{v:8.2f}"))
    job_time = stages["total_s"].sum()
    cpu_time = (stages["mean_cpu_s"] * stages["jobs"]).sum()
    peak = stages["max_rss_mb"].max()
    print(f"job time {job_time:.1f} s in {int(stages['jobs'].sum())} jobs "
          f"(ratio to wall {job_time / wall:.2f}: the parallelism -j2 achieved); "
          f"CPU time {cpu_time:.1f} s")
    goal = RUNS[name][1]
    wall_verdict = "met" if wall <= goal else "MISSED"
    memory_verdict = "met" if peak <= MEMORY_GOAL_MB else "MISSED"
    print(f"goal {TITLES[name]} <= {goal:.0f} s: {wall_verdict} ({wall:.1f} s); every job <= "
          f"{MEMORY_GOAL_MB:.0f} MB: {memory_verdict} (largest {peak:.0f} MB)")
    compute = stages.loc[[rule for rule in COMPUTE_STAGES if rule in stages.index],
                         "startup_cpu_s"]
    startup_verdict = "met" if (compute <= STARTUP_GOAL_S).all() else "MISSED"
    print(f"goal start-up <= {STARTUP_GOAL_S} s for the compute stages: {startup_verdict} "
          f"(largest {compute.max():.2f} s, {compute.idxmax()})")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", choices=tuple(RUNS), help="run just one of them")
    args = parser.parse_args()
    for name, (extra, _) in RUNS.items():
        if args.only and name != args.only:
            continue
        with tempfile.TemporaryDirectory(prefix="mcng-bench-") as tmp:
            workspace = clean_checkout(Path(tmp) / "mcng")
            wall = run_pipeline(workspace, extra)
            report(name, wall, add_startup(workspace, stage_table(workspace)))


if __name__ == "__main__":
    main()
