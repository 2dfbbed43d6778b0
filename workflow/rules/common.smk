# Configuration checks and helpers shared by every stage.
import compileall
import os
import sys

# The library next to this Snakefile, even where another copy of mcng is installed.
sys.path.insert(0, os.path.join(workflow.basedir, "src"))
sys.path.insert(1, os.path.join(workflow.basedir, "workflow"))

from snakemake.exceptions import WorkflowError
from snakemake_interrupts import keep_interrupts
from stage_job import job_param
from snakemake_timers import coalesce_reevaluations

from mcng.experiment.claims import load_claims, load_figure3
from mcng.pipeline.config import (ConfigError, base_net, net_settings, sweep_nets, swept_nets,
                         validate_config)
from mcng.learning.nets import needs_dimension
from mcng.report.sections import report_inputs, table_figures
from mcng.pipeline.sensitivity import validate_sensitivity
from mcng.pipeline.sources import file_sources, module_sources
from mcng.pipeline.stages import stage_params, world_params
from mcng.pipeline.stale_locks import claim_run

CONFIG_SCHEMA = os.path.join(workflow.basedir, "workflow/schemas/config.schema.yaml")
try:
    validate_config(config, CONFIG_SCHEMA)
    # Every variant of a sensitivity run, its merged config checked by the same validator.
    validate_sensitivity(config, CONFIG_SCHEMA)
except ConfigError as error:
    # Refuse before any job is planned, so nothing already computed is touched.
    raise WorkflowError(str(error)) from None

CLAIMS = "data/paper/behaviour_claims.yaml"
try:
    # A claim with an unknown kind, quantity, direction or side is refused here, by its id.
    load_claims(os.path.join(workflow.basedir, CLAIMS))
    load_figure3(os.path.join(workflow.basedir, CLAIMS))
except ValueError as error:
    raise WorkflowError(f"{CLAIMS}: {error}") from None

if workflow.is_main_process:
    # A run killed hard (SIGKILL, out of memory, power cut) leaves Snakemake's locks behind;
    # remove them if their owner is provably dead, and register this run as a live owner.
    RUN_OWNER = claim_run(".snakemake/locks", ".snakemake/mcng-owners")
    if RUN_OWNER.removed_locks:
        print(f"Removed Snakemake's locks, left by a run that was killed "
              f"({', '.join(RUN_OWNER.dead_owners)}, no longer running).", file=sys.stderr)
    elif RUN_OWNER.undecided:
        print(f"Snakemake's locks are {RUN_OWNER.undecided}: left in place.", file=sys.stderr)

if workflow.is_main_process and sys.flags.dont_write_bytecode:
    # With PYTHONDONTWRITEBYTECODE (set in many container images, and where this was measured)
    # no job keeps the bytecode of the library it imports, so every job compiles those modules
    # again: about 0.13 CPU s of a simulator job's start, 0.22 s for the whole library.  Compile
    # them once here instead (3 ms when they are current); a job reads what is there whatever
    # the setting.  py_compile writes each file atomically, so a concurrent run is safe.
    compileall.compile_dir(os.path.join(workflow.basedir, "src", "mcng"), quiet=1)



onstart:
    # Before the first job (and not on a dry run): compile the kernels ahead of time, once per
    # change of their source (mcng.common.aot; 10-25 s).  A job then loads them in a millisecond
    # instead of importing numba and loading its registries (about 1.1 CPU s a job here).
    if workflow.is_main_process:
        from mcng.common.aot import ensure_libraries

        ensure_libraries(sys.stderr)


# Snakemake's scheduler wakes itself once a second per timer, and its timers multiply with the
# jobs finished (workflow/snakemake_timers.py: over half a core of scheduling in a long run).
coalesce_reevaluations()
# Snakemake's main thread can lose a Ctrl-C (its log handler swallows KeyboardInterrupt; asyncio
# turns one into a task's cancellation): workflow/snakemake_interrupts.py keeps it.
keep_interrupts()

# Every stage is single-threaded (one core per job, as Snakemake schedules it). Snakemake
# limits the BLAS and OpenMP thread pools of a job to its threads; OpenCV's own pool it does
# not, and on frames this small its second thread only competes with the other job's core
# (cv2.remap measured twice as slow with both cores busy).
os.environ.setdefault("OPENCV_FOR_THREADS_NUM", "1")

SEEDS = [int(seed) for seed in config["seeds"]]
# Every trained net (with the sweep's size variants); the figures show the configured ones.
NETS = list(sweep_nets(config))
FIGURE_NETS = list(config["nets"])
SWEEP = bool(config["sweep"]["n_units"])
FIGURE_SEED = SEEDS[0]


wildcard_constraints:
    seed=r"\d+",
    net="|".join(NETS),
    control="literal|smoothed",
    lambda_final=r"[0-9.e+-]+",


def code(script):
    """A stage's script and every library file it imports, transitively.

    Listed under input:, they make an edit of the stage's code rerun the stage (Snakemake
    itself tracks a script: file by modification time only, and library files not at all).
    """
    path = os.path.join(workflow.basedir, "workflow", "scripts", f"{script}.py")
    return sorted(os.path.relpath(source) for source in file_sources(path))


# The figures drawn from the tables (the section list's entries with draw=), by name.
TABLE_FIGURES = table_figures()
# The report's templates and style sheet: an edit of one reruns the report, as code does.
REPORT_TEMPLATES = sorted(
    os.path.relpath(os.path.join(folder, name))
    for folder, _, names in os.walk(os.path.join(workflow.basedir, "src/mcng/report/templates"))
    for name in names)


# Every stage's script runs through workflow/stage_job.py (shell:), not Snakemake's script:
# directive, whose preamble imports Snakemake in every job (0.1 CPU s of a job's start here,
# beside the imports every stage has). The command names no absolute path (Snakemake reruns a
# shell rule whose command text changed): the interpreter and the runner come from the
# environment, set here in every Snakemake process, also a cluster job's.
os.environ["MCNG_STAGE_PYTHON"] = sys.executable
os.environ["MCNG_STAGE_JOB"] = os.path.join(workflow.basedir, "workflow", "stage_job.py")


def stage_command(stage):
    """The shell: of a stage: workflow/scripts/{stage}.py run by workflow/stage_job.py with
    the job's description (with_job) and its log."""
    return f'"$MCNG_STAGE_PYTHON" "$MCNG_STAGE_JOB" {stage} {{params.job:q}} {{log:q}}'


def with_job(params=None, /, **named):
    """A rule's params (values, or functions of the job's wildcards), and ``job``: the file
    with what workflow/stage_job.py gives the stage's script, written as the job is planned.

    ``job`` is derived from the job's files, so Snakemake leaves it out of its check for changed
    params; the params themselves stay, and that check sees them as before.
    """
    params = {**(params or {}), **named}
    describe_job = job_param(params)

    def job(wildcards, input, output):
        try:
            return describe_job(wildcards, input, output)
        except ValueError as error:  # a param JSON cannot carry: refused as the job is planned
            raise WorkflowError(str(error)) from None

    return {**params, "job": job}


def stage_param_functions(stage, part_of, config_of=lambda wildcards: config):
    """A stage's params: (mcng.pipeline.stages) as one function of a job's wildcards per param, for a
    stage whose slice depends on the job: its net or control rule (part_of), or its variant's
    config (config_of)."""

    def param(name):
        return lambda wildcards: stage_params(config_of(wildcards), stage,
                                              part_of(wildcards))[name]

    # The names are the same for every part; any part of this config tells them.
    sample_part = {"train_gas": NETS[0], "train_sensorimotor": NETS[0],
                   "magnification_cases": "literal"}.get(stage)
    return {name: param(name) for name in stage_params(config, stage, sample_part)}


def table_figure_code(wildcards):
    """The table_figure script's code and the figure module its entry names."""
    drawn_by = TABLE_FIGURES[wildcards.figure].draw.partition(":")[0]
    return sorted(set(code("table_figure"))
                  | {os.path.relpath(path) for path in module_sources(drawn_by)})


def dimension_input(wildcards):
    """Only controlled nets read d_GP, so the dimension stage does not rerun the plain NG."""
    if needs_dimension(net_settings(config, wildcards.net)):
        return DIMENSION.format(seed=wildcards.seed)
    return []


RANDOM_WALK = "data/raw/seed{seed}/random_walk.npz"
DIMENSION = "data/interim/seed{seed}/dimension.json"
GAS = "data/interim/seed{seed}/gas_{net}.npz"
SENSORIMOTOR = "data/interim/seed{seed}/sensorimotor_{net}.npz"
TRIALS = "data/processed/seed{seed}/trials_{net}.csv"
# Every frame the seed's trials met (mcng.experiment.shared_frames), for trials of the same world to share.
TRIAL_FRAMES = "data/processed/seed{seed}/trial_frames.npz"
# The magnification check's cases under one control rule and one end of the schedule: one job
# each, so that the rules and schedules run in parallel.
MAGNIFICATION_CASES = "data/interim/magnification/{control}_lambda{lambda_final}.csv"
# Each judging stage writes its verdicts here; the claims stage merges them into claims.csv.
VERDICTS = "reports/tables/verdicts/{source}.csv"
VERDICT_SOURCES = (["entropy", "behaviour", "representation", "magnification"]
                   + (["sweep"] if SWEEP else []))
