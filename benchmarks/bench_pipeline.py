"""A/B benchmark of the whole pipeline: two revisions, each from a fresh clone, interleaved.

    python benchmarks/bench_pipeline.py --baseline 6fb9600 --candidate HEAD --pairs 2
    python benchmarks/bench_pipeline.py --baseline 6fb9600 --run single --pairs 3
    python benchmarks/bench_pipeline.py --baseline 6fb9600 --run full --fresh-venv

What it measures: the wall time a user waits for ``snakemake -j2`` to go from a fresh ``git
clone`` to the report, for a baseline and a candidate revision of this repository (committed
revisions: uncommitted edits are not measured), with the same Python environment, and the
ratio candidate/baseline of the two revisions' median wall times.
This is the figure a speed budget is stated in (issue 30: the default run at most 1.25 times
the baseline), so it is measured the way a user meets it: nothing carried over between runs.
Every run clones the revision into a new folder and points ``NUMBA_CACHE_DIR`` inside it, so
no run reuses another's compiled kernels (a revision that builds ahead-of-time libraries beside
numba's cache builds them in every run too, as on a fresh clone); ``PYTHONPATH`` is the clone's
``src``, so the jobs import the clone's code whatever the environment has installed.

Timings on a shared machine drift with the load of everything else, so the runs of the two
revisions alternate, and each pair swaps the order of the one before (baseline, candidate,
candidate, baseline, ...): with plain ABAB the candidate would always run second, and a load
that rises or falls through the session would bias every pair the same way; with ABBA a steady
drift cancels over every two pairs.  Use at least two pairs; the medians and the ratio are
only as good as the load was even.

Per run it prints the wall time; the CPU time (user + system) of Snakemake and everything it
ran, which waiting for a core busy with other work does not inflate, so its ratio is a check on a
wall-time ratio taken under uneven load; Snakemake's job count; and the sums over the jobs'
``benchmark:`` files (``logs/benchmarks/**.tsv``): job wall time ``s`` and ``cpu_time``
(Snakemake samples a job's processes, so a job of a second or two is undercounted; the sums
show where the time went, the wall time is the measurement).  Then per rule, for each
revision, the median over its runs of the jobs' summed time, side by side, and whether the
headline tables (``reports/tables/entropy.csv``, ``claims.csv``) are byte-identical across all
runs: a ratio means most when both revisions did the same work, and a table that differs
says they did not (or that a change altered a random stream, which the regression fixture has
to record).

``--fresh-venv`` runs each revision in a new virtual environment without setuptools (created
with ``venv``, setuptools removed if the interpreter's ``ensurepip`` put it there, then ``pip
install -e <clone>[workflow]``, which needs PyPI): the case of a user on a Python whose
``venv`` no longer installs setuptools.  The install is not timed.

It prints; it asserts nothing.  A failed Snakemake run stops it with the end of Snakemake's log.
"""

from __future__ import annotations

import argparse
import csv
import difflib
import os
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PRESETS = {"single": ["config/single-seed.yaml"], "full": [],
           "sensitivity": ["config/sensitivity.yaml"]}
TABLES = ("reports/tables/entropy.csv", "reports/tables/claims.csv")
# Imported once before the first run, so the first run does not alone pay for reading the
# environment's libraries from disk into the page cache (or for matplotlib's font cache).
WARM_UP = "import numba, numpy, pandas, scipy, cv2, matplotlib.pyplot, snakemake"


@dataclass
class Run:
    label: str  # "baseline" or "candidate"
    revision: str  # the commit, abbreviated
    wall_s: float
    cpu_s: float  # user + system of Snakemake and everything it ran
    jobs: int  # Snakemake's count of the steps it ran
    rules: dict[str, list[float]] = field(default_factory=dict)  # rule: [jobs, s, cpu_time]
    tables: dict[str, bytes | None] = field(default_factory=dict)


def git(*args: str, cwd: Path = REPO) -> str:
    return subprocess.run(["git", *args], cwd=cwd, check=True, capture_output=True,
                          text=True).stdout.strip()


def clone(commit: str, destination: Path) -> Path:
    """A fresh clone of this repository at ``commit`` (detached) in ``destination``."""
    subprocess.run(["git", "clone", "-q", "--no-checkout", str(REPO), str(destination)],
                   check=True)
    git("checkout", "-q", "--detach", commit, cwd=destination)
    return destination


def fresh_venv(python: str, commit: str, folder: Path) -> str:
    """A new venv without setuptools, with ``commit``'s package and workflow extra installed
    (editable, from a clone of its own); returns its interpreter."""
    source = clone(commit, folder / "source")
    subprocess.run([python, "-m", "venv", str(folder / "venv")], check=True)
    venv_python = str(folder / "venv" / "bin" / "python")
    has_setuptools = [venv_python, "-c",
                      "import importlib.util, sys; "
                      "sys.exit(importlib.util.find_spec('setuptools') is None)"]
    if subprocess.run(has_setuptools).returncode == 0:  # ensurepip installs it before 3.12
        subprocess.run([venv_python, "-m", "pip", "uninstall", "-q", "-y", "setuptools"],
                       check=True)
    start = time.perf_counter()
    install = [venv_python, "-m", "pip", "install", "-q", "-e", f"{source}[workflow]"]
    installed = subprocess.run(install, capture_output=True, text=True)
    if installed.returncode != 0:
        sys.exit(f"{' '.join(install)} failed:\n{installed.stderr[-3000:]}")
    present = subprocess.run(has_setuptools).returncode == 0
    print(f"  venv for {commit[:7]}: installed in {time.perf_counter() - start:.0f} s; "
          f"setuptools {'PRESENT (a dependency installed it)' if present else 'absent'}")
    return venv_python


def environment(python: str, workspace: Path) -> dict[str, str]:
    """The run's environment: the interpreter's folder first on PATH (the jobs' ``python``),
    the clone's code, and a numba cache of the clone's own."""
    bin_dir = str(Path(python).parent)  # not resolved: a venv's bin, not the base interpreter's
    return {**os.environ, "PATH": os.pathsep.join([bin_dir, os.environ.get("PATH", "")]),
            "PYTHONPATH": str(workspace / "src"),
            "NUMBA_CACHE_DIR": str(workspace / ".numba-cache")}


def number(text: str) -> float:
    try:
        return float(text)
    except ValueError:  # "NA": Snakemake had no sample of the job
        return 0.0


def rule_sums(workspace: Path) -> dict[str, list[float]]:
    """Per rule: the jobs with a ``benchmark:`` file, their summed ``s`` and ``cpu_time``."""
    sums: dict[str, list[float]] = defaultdict(lambda: [0, 0.0, 0.0])
    root = workspace / "logs" / "benchmarks"
    for path in sorted(root.rglob("*.tsv")):
        with path.open(newline="") as handle:
            row = list(csv.DictReader(handle, delimiter="\t"))[-1]
        # --benchmark-extended names the rule; without it, the folder does.
        rule = row.get("rule_name") or path.relative_to(root).parts[0].removesuffix(".tsv")
        entry = sums[rule]
        entry[0] += 1
        entry[1] += number(row["s"])
        entry[2] += number(row["cpu_time"])
    return dict(sums)


def run_once(label: str, commit: str, python: str, configfiles: list[str],
             workspace: Path) -> Run:
    clone(commit, workspace)
    command = [python, "-m", "snakemake", "-j2", "--benchmark-extended"]
    if configfiles:  # one --configfile with every file: a repeated flag keeps only the last
        command += ["--configfile", *configfiles]
    log = workspace / "bench-snakemake.log"
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    with log.open("w") as handle:
        finished = subprocess.run(command, cwd=workspace, env=environment(python, workspace),
                                  stdout=handle, stderr=subprocess.STDOUT)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime
    text = log.read_text(errors="replace")
    if finished.returncode != 0:
        sys.exit(f"{label} {commit[:7]}: {' '.join(command)} failed in {workspace}:\n"
                 + "\n".join(text.splitlines()[-40:]))
    steps = re.findall(r"(\d+) of \d+ steps", text)
    tables = {name: (workspace / name).read_bytes() if (workspace / name).is_file() else None
              for name in TABLES}
    return Run(label, commit[:7], wall, cpu, int(steps[-1]) if steps else 0,
               rule_sums(workspace), tables)


def print_rules(runs: list[Run]) -> None:
    """Per rule and revision: the median over the revision's runs of jobs, s and cpu_time."""
    labels = ("baseline", "candidate")
    medians = {}
    for label in labels:
        mine = [run.rules for run in runs if run.label == label]
        names = {rule for rules in mine for rule in rules}
        medians[label] = {rule: [statistics.median(rules.get(rule, [0, 0.0, 0.0])[i]
                                                   for rules in mine) for i in range(3)]
                          for rule in names}
    names = sorted(set(medians["baseline"]) | set(medians["candidate"]),
                   key=lambda r: -max(medians[label].get(r, [0, 0.0])[1] for label in labels))
    print(f"\n{'rule':<28}{'baseline: jobs':>15}{'s':>9}{'cpu s':>9}"
          f"{'candidate: jobs':>17}{'s':>9}{'cpu s':>9}")
    totals = {label: [0.0, 0.0, 0.0] for label in labels}
    for rule in [*names, "total"]:
        cells = ""
        for label, width in zip(labels, (15, 17), strict=True):
            if rule == "total":
                jobs, seconds, cpu = totals[label]
            elif rule in medians[label]:
                jobs, seconds, cpu = medians[label][rule]
                totals[label] = [a + b for a, b in zip(totals[label], medians[label][rule],
                                                        strict=True)]
            else:
                cells += f"{'-':>{width}}{'-':>9}{'-':>9}"
                continue
            cells += f"{jobs:>{width}g}{seconds:>9.1f}{cpu:>9.1f}"
        print(f"{rule:<28}{cells}")


def print_tables(runs: list[Run]) -> None:
    """Whether each headline table is byte-identical across all runs, and how they differ."""
    print()
    for name in TABLES:
        versions = {run.label: run.tables[name] for run in reversed(runs)}  # each one's first
        within = all(run.tables[name] == versions[run.label] for run in runs)
        if None in versions.values():
            missing = [label for label, data in versions.items() if data is None]
            print(f"{name}: missing in {', '.join(missing)}")
        elif versions["baseline"] == versions["candidate"] and within:
            print(f"{name}: byte-identical in all {len(runs)} runs")
        else:
            note = "" if within else " (and a revision's own runs differ)"
            print(f"{name}: the revisions DIFFER{note}; first lines of the diff:")
            diff = difflib.unified_diff(
                versions["baseline"].decode(errors="replace").splitlines(),
                versions["candidate"].decode(errors="replace").splitlines(),
                "baseline", "candidate", lineterm="", n=0)
            for line in list(diff)[:20]:
                print(f"  {line}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", required=True, help="revision to compare against")
    parser.add_argument("--candidate", default="HEAD", help="revision measured (default HEAD)")
    parser.add_argument("--pairs", type=int, default=2, help="baseline/candidate pairs (2)")
    parser.add_argument("--run", choices=tuple(PRESETS), default="full",
                        help="full: the default config; single: one seed; sensitivity")
    parser.add_argument("--configfile", "--config", action="append", default=[],
                        metavar="FILE", help="more config files, relative to the clone")
    parser.add_argument("--python", default=sys.executable,
                        help="interpreter of the environment to run in (default: this one)")
    parser.add_argument("--fresh-venv", action="store_true",
                        help="a new venv without setuptools per revision (pip, PyPI)")
    parser.add_argument("--keep", type=Path, metavar="DIR",
                        help="keep each run's clone (and venvs) under DIR")
    args = parser.parse_args()

    commits = {"baseline": git("rev-parse", "--verify", f"{args.baseline}^{{commit}}"),
               "candidate": git("rev-parse", "--verify", f"{args.candidate}^{{commit}}")}
    configfiles = [*PRESETS[args.run], *args.configfile]
    root = args.keep or Path(tempfile.mkdtemp(prefix="mcng-bench-"))
    root.mkdir(parents=True, exist_ok=True)
    for label, commit in commits.items():
        print(f"{label} {commit[:7]}: {git('log', '-1', '--format=%s', commit)}")
    print(f"snakemake -j2 {' '.join(['--configfile', *configfiles]) if configfiles else ''}"
          f"  ({args.pairs} pairs, {os.cpu_count()} cores, in {root})")
    try:
        pythons = {label: args.python for label in commits}
        if args.fresh_venv:
            pythons = {label: fresh_venv(args.python, commit, root / f"venv-{label}")
                       for label, commit in commits.items()}
        for python in set(pythons.values()):
            subprocess.run([python, "-c", WARM_UP], check=True)
        order = [labels for pair in range(args.pairs)
                 for labels in (("baseline", "candidate") if pair % 2 == 0
                                else ("candidate", "baseline"))]
        runs = []
        for index, label in enumerate(order, start=1):
            load = os.getloadavg()[0]
            workspace = root / f"run{index}-{label}-{commits[label][:7]}"
            run = run_once(label, commits[label], pythons[label], configfiles, workspace)
            if not args.keep:
                shutil.rmtree(workspace)
            runs.append(run)
            job_s = sum(entry[1] for entry in run.rules.values())
            cpu_s = sum(entry[2] for entry in run.rules.values())
            print(f"run {index}/{len(order)}  {label:<9} {run.revision}  wall {run.wall_s:7.1f} s"
                  f"  CPU {run.cpu_s:7.1f} s  jobs {run.jobs:4d}"
                  f"  job time {job_s:7.1f} s  job CPU {cpu_s:7.1f} s"
                  f"  (load before {load:.1f}, after {os.getloadavg()[0]:.1f})", flush=True)
    finally:
        if not args.keep:
            shutil.rmtree(root, ignore_errors=True)

    median = {label: statistics.median(run.wall_s for run in runs if run.label == label)
              for label in commits}
    cpu = {label: statistics.median(run.cpu_s for run in runs if run.label == label)
           for label in commits}
    pair_ratios = [b.wall_s / a.wall_s if a.label == "baseline" else a.wall_s / b.wall_s
                   for a, b in zip(runs[::2], runs[1::2], strict=True)]
    print(f"\nmedian wall: baseline {median['baseline']:.1f} s, "
          f"candidate {median['candidate']:.1f} s")
    print(f"ratio candidate/baseline: {median['candidate'] / median['baseline']:.3f}"
          f"  (per pair: {', '.join(f'{ratio:.3f}' for ratio in pair_ratios)})")
    print(f"median CPU: baseline {cpu['baseline']:.1f} s, candidate {cpu['candidate']:.1f} s,"
          f" ratio {cpu['candidate'] / cpu['baseline']:.3f} (less swayed by other load)")
    print_rules(runs)
    print_tables(runs)


if __name__ == "__main__":
    main()
