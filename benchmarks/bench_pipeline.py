"""Benchmark: the whole pipeline from a clean checkout, each stage's start-up, work and memory.

    python benchmarks/bench_pipeline.py                      # one seed, the default run
    python benchmarks/bench_pipeline.py --only full          # just the default (ten seeds)
    python benchmarks/bench_pipeline.py --only sensitivity   # the sensitivity run

Each run starts from a fresh ``git clone`` of this repository's HEAD (so uncommitted edits are
not measured) and runs ``snakemake -j2`` on the default config (ten seeds); the single-seed
run adds ``config/single-seed.yaml`` (seeds: [0]), the sensitivity run
``config/sensitivity.yaml`` (only when asked for: it took 13-21 minutes here in December 2026).

Per stage it prints the number of jobs, the total, mean and largest job time, the mean CPU
time split into *start-up* (Python, the stage's runner and the script's imports: what a job
spends before its first line of work) and *work*, and the largest peak memory.  The wall
time comes from the rules' ``benchmark:`` files, the rest from the line each job ends its log
with (``mcng.pipeline.stagelog``: the operating system's account of the job's process, split where
the script opens its log); Snakemake's files sample a job once a second at first and so miss up to
a second of it.  A sensitivity variant's job counts as its rule's.

Then the run's *floor* on this machine, measured in the same run: what its jobs must spend
whatever our code does. Every job starts Python and the stage's runner (workflow/stage_job.py,
which gives the script its job instead of Snakemake's ``script:`` preamble); a job of a
stage that calls a compiled kernel also loads the kernels' ahead-of-time library that the run
built (mcng.common.aot) and makes a first call (where the run could build none: imports numba and
makes a first call, which loads numba's registries even for a kernel read from the cache). The
run's one build of that library is left out, as a run after it pays none. Every frame the run
simulated (the random walks, the online steps and the trials, counted from the outputs; a
variant's replayed online steps were not simulated, nor the trial frames shared between trials)
needs OpenCV's polar unwrap of the image and the frame's noise draws, the stream that keeps
observations identical byte for byte (the quickest way we have to draw it, ``mcng.world.pcg64``'s
compiled PCG64, which makes NumPy's stream faster than NumPy's ``random_raw``). The floor
leaves out everything else (rendering, ray casting, the nets' training, the theory check,
Snakemake's own scheduling), so no run of this job graph can be faster on this machine with
this many cores.

Beside it, the least the run needs with *today's* camera: the floor's start-ups, every frame at
the camera's whole cost (``OmniCamera.observe``, rendering, unwrap, colour and fields, in this
process, the fastest of interleaved batches) and the work, as this run measured it, of every
stage that simulates nothing (the gases, the theory check, the tables, figures and report). It
leaves out the simulating stages' own work around the frames (the robot's physics, the
learning, the planning) and Snakemake's, so a goal below it needs a cheaper camera (or faster
stages that simulate nothing), not a leaner loop around the frames.  With Snakemake's process
added as the run spent it (its scheduling and ``benchmark:`` sampling, the kernels' one build,
the jobs' shells), it is the least this job graph needs with today's camera and today's
Snakemake: what the run spent above that is the simulating stages' work around their frames,
and their frames costing more in the jobs than in this process's batches.

Last, the figures against the goals, each beside the floor: issue 11, the default run
<= 3 min; issue 13, ten seeds <= 90 s, a single seed <= 20 s, every job <= 1 GB and start-up
<= 0.5 s for the compute stages (beside the least a stage that calls a kernel starts in);
issue 14, the sensitivity run <= 15 min.  It
prints; it asserts nothing.
"""

from __future__ import annotations

import argparse
import itertools
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

# One OpenCV thread, as in the workflow's jobs (workflow/rules/common.smk), for the frame floor;
# set before cv2 is first imported.
os.environ.setdefault("OPENCV_FOR_THREADS_NUM", "1")

import numpy as np
import pandas as pd

from mcng.pipeline.config import load_config
from mcng.pipeline.sensitivity import Reuse, default_config, reuse_plan, variants
from mcng.pipeline.stagelog import read_resources
from mcng.world.camera import OmniCamera
from mcng.world.pcg64 import uniform_uint16
from mcng.world.scenario import load_scenario

REPO = Path(__file__).resolve().parents[1]
# name: (extra snakemake arguments, wall-time goals in seconds: {goal: seconds})
RUNS = {"single": (["--configfile", "config/single-seed.yaml"],
                   {"issue 13, a single seed": 20.0}),
        "full": ([], {"issue 13, ten seeds": 90.0, "issue 11, the default run": 180.0}),
        "sensitivity": (["--configfile", "config/sensitivity.yaml"],
                        {"issue 14, the sensitivity run": 900.0})}
TITLES = {"single": "paper-scale single seed", "full": "the default run (ten seeds)",
          "sensitivity": "the sensitivity run (the default and its variants)"}
# Run by default: the sensitivity run takes a quarter of an hour or more here (--only sensitivity).
DEFAULT_RUNS = ("single", "full")
MEMORY_GOAL_MB = 1000.0
STARTUP_GOAL_S = 0.5
# The stages that compute (the others plot, test or write the report).
COMPUTE_STAGES = ("collect", "dimension", "train_gas", "train_sensorimotor", "trials",
                  "magnification_check")
# What a job runs before its script: the stage's runner (workflow/stage_job.py) and its imports.
RUNNER_START = "import sys\nsys.path.insert(0, {workflow!r})\nimport stage_job"
# The stages every job of which calls a compiled kernel: the camera (collect, and the online
# steps and trials), the NG (train_gas, magnification_cases).
KERNEL_STAGES = ("collect", "train_gas", "train_sensorimotor", "trials", "magnification_cases")
# The stages that simulate frames (a replaying train_sensorimotor job simulates none but counts
# here: its work is left out of the bound with today's camera, which keeps the bound low).
SIMULATING_STAGES = ("collect", "train_sensorimotor", "trials")
# The least a job that calls a compiled kernel pays: loading the kernels' ahead-of-time library
# the run built (mcng.common.aot) and a first call of one of its functions; or, where the library
# could not be built, numba's import and a first call of a kernel from numba's cache.
FLOOR_LIBRARY_LOAD = """import importlib.util, json, sys
import numpy as np
spec = importlib.util.spec_from_file_location({name!r}, {path!r})
library = importlib.util.module_from_spec(spec)
spec.loader.exec_module(library)
"""
FLOOR_LIBRARY_CALL = """kernels = json.load(open({metadata!r}))["kernels"]
getattr(library, kernels["mcng.learning.gas.winners"][0]["export"])(np.zeros((1, 8)), np.ones((2,
8)))
"""
FLOOR_KERNEL = """from mcng.common.jit import njit


@njit(cache=True)
def one(x):
    return x + 1
"""
FLOOR_KERNEL_CALL = "import floor_kernel\nfloor_kernel.one(1)"
FRAME_FLOOR_REPEATS = (7, 300)  # batches, frames per batch
CAMERA = "the whole camera"  # frame_seconds's part that is not the floor's


def clean_checkout(destination: Path) -> Path:
    subprocess.run(["git", "clone", "-q", str(REPO), str(destination)], check=True)
    return destination


@dataclass(frozen=True)
class Run:
    """A run's wall time and the CPU time of Snakemake and everything it started (s)."""

    wall_s: float
    cpu_s: float


def run_pipeline(workspace: Path, extra: list[str]) -> Run:
    """``snakemake -j2`` in ``workspace``: its wall time, and its CPU time with its children's."""
    command = [sys.executable, "-m", "snakemake", "-j2", *extra]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    finished = subprocess.run(command, cwd=workspace, capture_output=True, text=True,
                              env={**os.environ, "PYTHONPATH": str(workspace / "src")})
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if finished.returncode != 0:
        sys.exit(f"{' '.join(command)} failed:\n{finished.stderr[-3000:]}")
    cpu = after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime
    return Run(wall, cpu)


def stage_table(workspace: Path) -> pd.DataFrame:
    """Per rule: jobs, total and largest job time (s), mean CPU time (s) in all, before the
    stage began and in its work, largest peak memory (MB).  Job times are the ``benchmark:``
    files' wall ``s``; the rest is the job's own account at the end of its log
    (mcng.pipeline.stagelog)."""
    rows = []
    root = workspace / "logs" / "benchmarks"
    for path in sorted(root.rglob("*.tsv")):
        data = pd.read_csv(path, sep="\t")
        relative = path.relative_to(root)
        # A sensitivity variant's job (sensitivity/{variant}/{rule}/...) counts as its rule's.
        parts = relative.parts
        rule = (parts[2] if parts[0] == "sensitivity" else parts[0]).removesuffix(".tsv")
        used = read_resources(workspace / "logs" / relative.with_suffix(".log"))
        if used is None:
            sys.exit(f"{relative.with_suffix('.log')}: the job's log has no resources line")
        rows.append({"rule": rule, "s": data["s"].iloc[-1], "cpu": used.cpu_s,
                     "startup": used.startup_s, "work": used.work_s, "peak": used.peak_mb})
    jobs = pd.DataFrame(rows)
    return (jobs.groupby("rule", sort=False)
            .agg(jobs=("s", "size"), total_s=("s", "sum"), max_job_s=("s", "max"),
                 mean_cpu_s=("cpu", "mean"), startup_cpu_s=("startup", "mean"),
                 work_cpu_s=("work", "mean"), max_rss_mb=("peak", "max"))
            .sort_values("total_s", ascending=False))


def child_cpu_seconds(code: str, cwd: Path, environment: dict[str, str],
                      repeats: int = 3) -> float:
    """Median CPU time (user + system) of a fresh interpreter running ``code``."""
    times = []
    for _ in range(repeats):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        subprocess.run([sys.executable, "-c", code], cwd=cwd, check=True, env=environment)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        times.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return statistics.median(times)


def built_library(workspace: Path) -> tuple[str, Path, Path] | None:
    """The nets' ahead-of-time library the run in ``workspace`` built (module name, file,
    metadata), or None if there is none."""
    code = ("from mcng.common.aot import current_paths\np = current_paths(\"nets\")\n"
            "print(p.module_name, p.module, p.metadata, sep='\\n')")
    found = subprocess.run([sys.executable, "-c", code], cwd=workspace, capture_output=True,
                           text=True, check=True,
                           env={**os.environ, "PYTHONPATH": str(workspace / "src")})
    name, module, metadata = found.stdout.splitlines()
    return (name, Path(module), Path(metadata)) if Path(metadata).exists() else None


def job_floor_seconds(workspace: Path) -> dict[str, float | str]:
    """The least CPU time a job pays: a script job; a job calling a kernel, before its work
    (the library loaded, or numba imported) and to its first call; and which of the two."""
    library = built_library(workspace)
    runner = RUNNER_START.format(workflow=str(workspace / "workflow"))
    with tempfile.TemporaryDirectory(prefix="mcng-floor-") as tmp:
        environment = {**os.environ, "PYTHONPATH": os.pathsep.join([tmp, str(workspace / "src")]),
                       "NUMBA_CACHE_DIR": tmp}
        if library is not None:
            name, module, metadata = library
            start_up = f"{runner}\n{FLOOR_LIBRARY_LOAD.format(name=name, path=str(module))}"
            kernel_job = f"{start_up}\n{FLOOR_LIBRARY_CALL.format(metadata=str(metadata))}"
            kind = "Python, the stage's runner, loading the kernels' library and a first call"
        else:
            Path(tmp, "floor_kernel.py").write_text(FLOOR_KERNEL, encoding="utf-8")
            start_up = f"{runner}\nfrom mcng.common.jit import njit"
            kernel_job = f"{runner}\n{FLOOR_KERNEL_CALL}"
            child_cpu_seconds(kernel_job, workspace, environment, repeats=1)  # compile, cache
            kind = ("Python, the stage's runner, numba's import and first call: the run built "
                    "no ahead-of-time library")
        return {"script": child_cpu_seconds(runner, workspace, environment),
                "kernel start-up": child_cpu_seconds(start_up, workspace, environment),
                "kernel": child_cpu_seconds(kernel_job, workspace, environment),
                "kind": kind}


def frame_seconds(workspace: Path) -> dict[str, float]:
    """CPU seconds per frame of the default camera's polar unwrap, of its noise draws (the
    floor's parts) and of its whole frame (``observe``: render, unwrap, colour and fields, with
    noise, over the scenario's starts); interleaved, the fastest batch of each: the least each
    takes."""
    config = load_config([workspace / "config" / "config.yaml"])
    scenario = load_scenario(workspace / config["scenario"])
    camera = OmniCamera(scenario, config["camera"])
    rng = np.random.default_rng(0)
    image = camera.render(next(iter(scenario.starts.values())), rng).copy()
    poses = itertools.cycle(scenario.starts.values())
    parts = {"unwrap": lambda: camera.unwrap(image),
             "noise draws": lambda: uniform_uint16(rng, image.size),
             CAMERA: lambda: camera.observe(next(poses), rng)}
    batches, frames = FRAME_FLOOR_REPEATS
    best = dict.fromkeys(parts, float("inf"))
    for _ in range(batches):
        for part, run in parts.items():
            start = time.process_time()
            for _ in range(frames):
                run()
            best[part] = min(best[part], (time.process_time() - start) / frames)
    return best


def replayed_results(workspace: Path, extra: list[str]) -> set[Path]:
    """The sensitivity variants' sensorimotor results learned along the default's recorded
    path (mcng.pipeline.sensitivity.Reuse.REPLAY): their online steps were not simulated."""
    configs = [workspace / "config" / "config.yaml"]
    configs += [workspace / value for flag, value in itertools.pairwise(extra)
                if flag == "--configfile"]
    config = load_config(configs)
    default = default_config(config)
    replayed = set()
    for name, variant in variants(config).items():
        for (stage, net), plan in reuse_plan(default, variant.config).items():
            if stage == "train_sensorimotor" and plan is Reuse.REPLAY:
                replayed.update(workspace.glob(
                    f"data/sensitivity/{name}/interim/seed*/sensorimotor_{net}.npz"))
    return replayed


def frames_simulated(workspace: Path, extra: list[str]) -> dict[str, int]:
    """Frames the run rendered, counted from its outputs (a sensitivity variant's under
    data/sensitivity/): the random walks, the online steps, and the trials' frames each trials
    job met first (its trial_frames.npz less the frames it took from the default's)."""
    replayed = replayed_results(workspace, extra)

    def steps(pattern: str, key: str) -> int:
        total = 0
        for path in sorted(set(workspace.glob(pattern)) - replayed):
            with np.load(path) as arrays:
                total += arrays[key].shape[0]
        return total

    trial_frames = 0
    for path in sorted(workspace.glob("data/**/trial_frames.npz")):
        with np.load(path) as arrays:
            trial_frames += arrays["parent"].shape[0] - int(arrays["inherited"])
    return {"random walks": steps("data/**/random_walk.npz", "actions"),
            "online steps": steps("data/**/sensorimotor_*.npz", "online_command"),
            "trials": trial_frames}


@dataclass(frozen=True)
class Floor:
    """A run's floor on this machine, and its least time with today's camera (see the module's
    docstring)."""

    wall_s: float  # the least wall time of the run
    kernel_startup_s: float  # the least CPU time before a kernel stage's work
    camera_wall_s: float  # the least wall time with today's camera and non-simulating stages
    snakemake_wall_s: float  # that, with Snakemake's process as this run spent it
    account: str  # how they were reached, for the reader


def floor_of(workspace: Path, extra: list[str], stages: pd.DataFrame,
             snakemake_cpu_s: float) -> Floor:
    """The run's floor, measured now; ``snakemake_cpu_s`` is what the run spent besides its
    jobs' scripts (:func:`outside_jobs_cpu_seconds`)."""
    job_floor = job_floor_seconds(workspace)
    frame_floor = frame_seconds(workspace)
    per_camera_frame = frame_floor.pop(CAMERA)
    frames = frames_simulated(workspace, extra)
    kernel_jobs = int(stages.loc[stages.index.isin(KERNEL_STAGES), "jobs"].sum())
    other_jobs = int(stages["jobs"].sum()) - kernel_jobs
    startup = kernel_jobs * job_floor["kernel"] + other_jobs * job_floor["script"]
    per_frame = sum(frame_floor.values())
    n_frames = sum(frames.values())
    cores = os.cpu_count() or 1
    total = startup + n_frames * per_frame
    frame_counts = ", ".join(f"{part} {count:,}" for part, count in frames.items())
    frame_parts = ", ".join(f"{part} {value * 1e6:.0f}" for part, value in frame_floor.items())
    other_work = non_simulating_work(stages)
    with_camera = startup + n_frames * per_camera_frame + other_work
    with_snakemake = with_camera + snakemake_cpu_s
    account = (
        "floor on this machine, measured now (what no change of our code removes):\n"
        f"  start-up: {kernel_jobs} jobs calling a compiled kernel x {job_floor['kernel']:.2f} s"
        f" ({job_floor['kind']})"
        f" + {other_jobs} other jobs x {job_floor['script']:.2f} s = {startup:.0f} CPU s\n"
        f"  frames: {n_frames:,} ({frame_counts}) x {per_frame * 1e6:.0f} us ({frame_parts})"
        f" = {n_frames * per_frame:.0f} CPU s\n"
        f"  = {total:.0f} CPU s: at least {total / cores:.0f} s wall on {cores} cores\n"
        "with today's camera, measured now (the floor's start-ups, each frame's whole camera, "
        "the non-simulating stages' work in this run):\n"
        f"  start-up {startup:.0f} + frames {n_frames:,} x {per_camera_frame * 1e6:.0f} us"
        f" = {n_frames * per_camera_frame:.0f} + the non-simulating stages' work"
        f" {other_work:.0f} = {with_camera:.0f} CPU s: at least {with_camera / cores:.0f} s wall"
        f" on {cores} cores\n"
        "with today's camera and this run's Snakemake (its own process, the kernels' build and "
        "the jobs' shells, as this run spent them):\n"
        f"  {with_camera:.0f} + {snakemake_cpu_s:.0f} = {with_snakemake:.0f} CPU s: at least "
        f"{with_snakemake / cores:.0f} s wall on {cores} cores; the rest of the run's CPU time is "
        "the simulating stages' work around their frames, and their frames costing more in the "
        "jobs than here")
    return Floor(total / cores, job_floor["kernel start-up"], with_camera / cores,
                 with_snakemake / cores, account)


def jobs_cpu_seconds(stages: pd.DataFrame) -> float:
    """CPU seconds of the run's jobs' scripts, start-up and work, from their logs."""
    return float((stages["mean_cpu_s"] * stages["jobs"]).sum())


def outside_jobs_cpu_seconds(run: Run, stages: pd.DataFrame) -> float:
    """CPU seconds the run spent besides its jobs' scripts: Snakemake's own process, the
    kernels' build and the jobs' shells."""
    return run.cpu_s - jobs_cpu_seconds(stages)


def non_simulating_work(stages: pd.DataFrame) -> float:
    """CPU seconds of work (after start-up) of the run's stages that simulate no frame."""
    others = stages.loc[~stages.index.isin(SIMULATING_STAGES)]
    return float((others["work_cpu_s"] * others["jobs"]).sum())


def report(name: str, run: Run, stages: pd.DataFrame, floor: Floor) -> None:
    wall = run.wall_s
    print(f"\n== {TITLES[name]}: {wall:.1f} s wall on {os.cpu_count()} cores "
          f"(load average before the run: {os.getloadavg()[0]:.1f})")
    print(stages.to_string(float_format=lambda v: f"{v:8.2f}"))
    job_time = stages["total_s"].sum()
    cpu_time = jobs_cpu_seconds(stages)
    peak = stages["max_rss_mb"].max()
    print(f"job time {job_time:.1f} s in {int(stages['jobs'].sum())} jobs "
          f"(ratio to wall {job_time / wall:.2f}: the parallelism -j2 achieved); "
          f"CPU time {cpu_time:.1f} s; Snakemake's own process and what it ran besides the "
          f"jobs' scripts (the kernels' build, the jobs' shells) "
          f"{outside_jobs_cpu_seconds(run, stages):.1f} CPU s")
    print(floor.account)
    for label, goal in RUNS[name][1].items():
        verdict = "met" if wall <= goal else "MISSED"
        reach = ("below this machine's floor" if goal < floor.wall_s
                 else "above this machine's floor")
        camera = "below" if goal < floor.camera_wall_s else "above"
        snakemake = "below" if goal < floor.snakemake_wall_s else "above"
        print(f"goal ({label}) <= {goal:.0f} s: {verdict} ({wall:.1f} s); the goal is {reach} "
              f"({floor.wall_s:.0f} s), {camera} the least with today's camera "
              f"({floor.camera_wall_s:.0f} s) and {snakemake} that with this run's Snakemake "
              f"({floor.snakemake_wall_s:.0f} s)")
    memory_verdict = "met" if peak <= MEMORY_GOAL_MB else "MISSED"
    print(f"goal every job <= {MEMORY_GOAL_MB:.0f} MB: {memory_verdict} "
          f"(largest {peak:.0f} MB)")
    compute = stages.loc[[rule for rule in COMPUTE_STAGES if rule in stages.index],
                         "startup_cpu_s"]
    startup_verdict = "met" if (compute <= STARTUP_GOAL_S).all() else "MISSED"
    print(f"goal start-up <= {STARTUP_GOAL_S} s for the compute stages: {startup_verdict} "
          f"(largest {compute.max():.2f} s, {compute.idxmax()}); a stage that calls a kernel "
          f"starts in no less than {floor.kernel_startup_s:.2f} s here (the floor's start-up "
          "of such a job, before its first call)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", choices=tuple(RUNS), help="run just one of them")
    args = parser.parse_args()
    for name, (extra, _) in RUNS.items():
        if name != args.only if args.only else name not in DEFAULT_RUNS:
            continue
        with tempfile.TemporaryDirectory(prefix="mcng-bench-") as tmp:
            workspace = clean_checkout(Path(tmp) / "mcng")
            run = run_pipeline(workspace, extra)
            stages = stage_table(workspace)
            report(name, run, stages,
                   floor_of(workspace, extra, stages, outside_jobs_cpu_seconds(run, stages)))


if __name__ == "__main__":
    main()
