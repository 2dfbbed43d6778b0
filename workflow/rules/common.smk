# Configuration checks, paths and the functions the rules call (no rules here).
import os
import re
import sys

from snakemake.exceptions import WorkflowError

# The library next to this Snakefile, even where another copy of mcng is installed: for this
# process, and for every job's script (a job's Python starts from this process's environment).
LIBRARY = os.path.join(workflow.basedir, "src")
sys.path.insert(0, LIBRARY)
os.environ.update(
    PYTHONPATH=os.pathsep.join(filter(None, [LIBRARY, os.environ.get("PYTHONPATH")]))
)

from mcng.experiment.claims import load_claims, load_figure3
from mcng.pipeline.config import (
    ConfigError,
    acting_counterparts,
    acting_nets,
    base_net,
    closed_gas_nets,
    closed_set_nets,
    gas_nets,
    plain_counterparts,
    sweep_nets,
    swept_nets,
    validate_config,
)
from mcng.pipeline.sensitivity import (
    CONSTANTS,
    DEFAULT,
    GRID,
    Reuse,
    axis_variants,
    default_config,
    result_owners,
    reuse_plan,
    validate_sensitivity,
    variants,
)
from mcng.pipeline.sources import file_sources, module_sources
from mcng.pipeline.stages import reads_dimension, stage_params
from mcng.report.sections import report_inputs, table_figures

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
    # A claim with an unknown kind, quantity, direction, side or net is refused here, by its
    # id; so is a Figure 3 row of a net that is not configured.
    load_claims(os.path.join(workflow.basedir, CLAIMS), nets=list(config["nets"]))
    load_figure3(os.path.join(workflow.basedir, CLAIMS), nets=list(config["nets"]))
except ValueError as error:
    raise WorkflowError(f"{CLAIMS}: {error}") from None

# Every stage is single-threaded (one core per job, as Snakemake schedules it). Snakemake
# limits the BLAS and OpenMP thread pools of a job to its threads; OpenCV's own pool it does
# not, and on frames this small its second thread only competes with the other job's core.
os.environ.setdefault("OPENCV_FOR_THREADS_NUM", "1")

SEEDS = [int(seed) for seed in config["seeds"]]
# Every trained net (with the sweep's size variants); the figures show the configured ones.
NETS = list(sweep_nets(config))
FIGURE_NETS = list(config["nets"])
# The nets that are gases: a perfect map has no gas to train, draw or place in sensory space,
# but learns, is tried and is judged like every net.
GAS_NETS = gas_nets(config)
# The nets that learn their map while acting (config/beyond.yaml), and those whose map and
# weights are learned on the random walk and its online steps (the gas stage trains the gases
# among them).
ACTING_NETS = acting_nets(config)
CLOSED_NETS = closed_set_nets(config)
CLOSED_GAS_NETS = closed_gas_nets(config)
# The closed-set gases of the learning curve (its perfect maps have no gas file).
CURVE_GAS_NETS = [net for net in config["learning_curve"]["nets"] if net in GAS_NETS]
FIGURE_GAS_NETS = gas_nets(config, with_sweep=False)
SWEEP = bool(config["sweep"]["n_units"])
FIGURE_SEED = SEEDS[0]

RANDOM_WALK = "data/raw/seed{seed}/random_walk.npz"
DIMENSION = "data/interim/seed{seed}/dimension.json"
GAS = "data/interim/seed{seed}/gas_{net}.npz"
SENSORIMOTOR = "data/interim/seed{seed}/sensorimotor_{net}.npz"
TRIALS = "data/processed/seed{seed}/trials_{net}.csv"
# An acting net's map and weights at each checkpoint of its life; every net of the learning
# curve tried at each.
ACTING_COPIES = "data/interim/seed{seed}/acting_{net}.npz"
LEARNING_CURVE = "data/processed/seed{seed}/learning_curve.csv"
# Each acting net with the closed-set net it is compared with.
ACTING_CLOSED = acting_counterparts(config)
# The magnification check's cases under one control and one end of the schedule, one job
# each, so that the rules and schedules run in parallel.
MAGNIFICATION_CASES = "data/interim/magnification/{control}_lambda{lambda_final}.csv"
# Each judging stage writes its verdicts here; the claims stage merges them into claims.csv.
VERDICTS = "reports/tables/verdicts/{source}.csv"
VERDICT_SOURCES = ["entropy", "behaviour", "representation", "magnification"] + (
    ["sweep"] if SWEEP else []
)
# A sensitivity variant judges the paper's claims again; the learning curves are the run's own.
VARIANT_VERDICT_SOURCES = list(VERDICT_SOURCES)
VERDICT_SOURCES += ["learning_curves"] if ACTING_NETS else []


def code(script):
    """A stage's script and every library file it imports, transitively.

    Listed under input:, they make an edit of the stage's code rerun the stage (Snakemake
    itself tracks a script file by modification time only, and library files not at all).
    """
    path = os.path.join(workflow.basedir, "workflow", "scripts", f"{script}.py")
    return sorted(os.path.relpath(source) for source in file_sources(path))


# The figures drawn from the tables (the section list's entries with draw=), by name.
TABLE_FIGURES = table_figures()
# The report's templates and style sheet: an edit of one reruns the report, as code does.
REPORT_TEMPLATES = sorted(
    os.path.relpath(os.path.join(folder, name))
    for folder, _, names in os.walk(
        os.path.join(workflow.basedir, "src/mcng/report/templates")
    )
    for name in names
)


def stage_param_functions(stage, part_of, config_of=lambda wildcards: config):
    """A stage's params (mcng.pipeline.stages) as one function of a job's wildcards per param,
    for a stage whose slice depends on the job: its net or its control (part_of), or its
    variant's config (config_of)."""

    def param(name):
        return lambda wildcards: stage_params(
            config_of(wildcards), stage, part_of(wildcards)
        )[name]

    # The names are the same for every part; any part of this config tells them.
    sample_part = {"magnification_cases": "literal"}.get(stage)
    return {name: param(name) for name in stage_params(config, stage, sample_part)}


def table_figure_code(wildcards):
    """The table_figure script's code and the figure module its entry names."""
    drawn_by = TABLE_FIGURES[wildcards.figure].draw.partition(":")[0]
    return sorted(
        set(code("table_figure"))
        | {os.path.relpath(path) for path in module_sources(drawn_by)}
    )


def dimension_input(wildcards):
    """The seed's d_GP, where a net of the gas job reads it."""
    return DIMENSION.format(seed=wildcards.seed) if reads_dimension(config) else []


def report_files(wildcards):
    """Every table, figure and animation the page embeds, from the section list."""
    return report_inputs(config)


# ---- The sensitivity run (config/sensitivity.yaml; workflow/rules/sensitivity.smk) --------
# A variant's job reads the default's file wherever the variant reuses it: the stage reads
# nothing the variant changes, nor any result that does (mcng.pipeline.sensitivity.reuse_plan);
# and an earlier variant's where the two compute the same result (result_owners: a grid's
# depths at one collision penalty learn its sensorimotor weights once).

VARIANTS = variants(config)
REUSE = {
    name: reuse_plan(default_config(config), variant.config)
    for name, variant in VARIANTS.items()
}
OWNERS = result_owners(default_config(config), list(VARIANTS.values()))
# The one-axis variants (the sensitivity table's), the grid's (the contrast's) and the
# constants map's.
AXIS_VARIANTS = [variant.name for variant in axis_variants(config)]
GRID_VARIANTS = [name for name, variant in VARIANTS.items() if variant.axis == GRID]
CONSTANTS_VARIANTS = [
    name for name, variant in VARIANTS.items() if variant.axis == CONSTANTS
]
# The variants that train every configured gas, and the gases of a constants variant (the
# same for each: the map varies gas keys only).
FULL_NET_VARIANTS = [name for name in VARIANTS if name not in CONSTANTS_VARIANTS]
CONSTANTS_GAS_NETS = (
    gas_nets(VARIANTS[CONSTANTS_VARIANTS[0]].config) if CONSTANTS_VARIANTS else []
)


def variant_pattern(names):
    """A wildcard pattern matching exactly these variants ((?!) matches nothing)."""
    return "|".join(map(re.escape, names)) or "(?!)"


# Which stage writes each source's verdicts; the theory check's are always the default's
# (a variant may not change what it reads).
VERDICT_STAGES = {
    "entropy": "entropy_table",
    "behaviour": "behaviour_table",
    "representation": "sensory_statistics",
}


def in_variant(path):
    """A default output's path in a variant: data/raw/x -> data/sensitivity/{variant}/raw/x,
    reports/tables/x -> data/sensitivity/{variant}/tables/x."""
    return f"data/sensitivity/{{variant}}/{str(path).split('/', 1)[1]}"


def variant_log(path):
    """A default log or benchmark path in a variant: logs/sensitivity/{variant}/..."""
    for top in ("logs/benchmarks/", "logs/"):
        if str(path).startswith(top):
            return f"{top}sensitivity/{{variant}}/{str(path).removeprefix(top)}"
    raise ValueError(f"not a log path: {path}")


def variant_paths(outputs):
    """A rule's unnamed outputs in a variant (a rule names all of its outputs or none)."""
    return [] if outputs.keys() else [in_variant(path) for path in outputs]


def variant_named_paths(outputs):
    """A rule's named outputs in a variant, by the names its script reads (a name may stand for
    several files, as the trials' one per net)."""
    return {
        name: (
            in_variant(paths)
            if isinstance(paths, str)
            else list(map(in_variant, paths))
        )
        for name, paths in outputs.items()
    }


def variant_file(variant, path, stage, part=None, **wildcards):
    """The file a variant's job reads: the default's where the variant reuses the result of the
    stage that writes it, an earlier variant's where that one computes the same, else the
    variant's own."""
    owner = OWNERS[variant][(stage, part)]
    if owner == DEFAULT:
        return path.format(**wildcards)
    return in_variant(path).format(variant=owner, **wildcards)


def variant_config(wildcards):
    return VARIANTS[wildcards.variant].config


def variant_params(stage, part_of=lambda wildcards: None):
    """A stage's params: computed from the job's variant's config."""
    return stage_param_functions(stage, part_of, config_of=variant_config)


def variant_nets(wildcards):
    return list(sweep_nets(variant_config(wildcards)))


def walk_of(wildcards, seed=None):
    return variant_file(
        wildcards.variant,
        RANDOM_WALK,
        "collect",
        seed=wildcards.seed if seed is None else seed,
    )


def gases_of(wildcards, seeds):
    return [
        variant_file(wildcards.variant, GAS, "train_gas", seed=seed, net=net)
        for seed in seeds
        for net in gas_nets(variant_config(wildcards))
    ]


def sensorimotor_of(wildcards):
    return [
        variant_file(
            wildcards.variant,
            SENSORIMOTOR,
            "train_sensorimotor",
            seed=wildcards.seed,
            net=net,
        )
        for net in variant_nets(wildcards)
    ]


def trials_of(wildcards):
    return [
        variant_file(wildcards.variant, TRIALS, "trials", seed=seed, net=net)
        for seed in SEEDS
        for net in variant_nets(wildcards)
    ]


def replayed_sensorimotor(wildcards):
    """The default's sensorimotor results of the seed, every net's, where the variant replays
    their online paths (learns them again under its own reward instead of simulating them).
    """
    if REUSE[wildcards.variant][("train_sensorimotor", None)] is Reuse.REPLAY:
        return [SENSORIMOTOR.format(seed=wildcards.seed, net=net) for net in NETS]
    return []


def scenario_of(wildcards):
    return variant_config(wildcards)["scenario"]


def variant_dimension(wildcards):
    """The seed's d_GP, where a net of the variant's gas job reads it."""
    if reads_dimension(variant_config(wildcards)):
        return variant_file(
            wildcards.variant, DIMENSION, "dimension", seed=wildcards.seed
        )
    return []


def variant_verdicts(variant, source):
    """A variant's verdicts of one source (the theory check's are the default's)."""
    path = VERDICTS.format(source=source)
    if source not in VERDICT_STAGES:
        return path
    return variant_file(variant, path, VERDICT_STAGES[source])


def variant_claims(variant):
    return variant_file(variant, "reports/tables/claims.csv", "claims")


def variant_by_seed(variant):
    """A variant's behaviour per net, side and seed (the contrast's input)."""
    return variant_file(
        variant, "reports/tables/behaviour_by_seed.csv", "behaviour_table"
    )


# ---- The constants map (config/constants.yaml; the constants_table rule) ------------------
# Its points are the default run and every constants variant. The map asks each point for its
# literal nets' gases, its entropy and representation tables and its theory check under the
# literal control at its own lambda_final, and for nothing else; so a variant runs no
# sensorimotor learning and no trials, although they read its gases.
CONSTANTS_POINTS = [DEFAULT] + CONSTANTS_VARIANTS if CONSTANTS_VARIANTS else []


def point_config(point):
    return default_config(config) if point == DEFAULT else VARIANTS[point].config


def point_file(point, path, stage, part=None, **wildcards):
    """A map point's file: the default's own, or what its variant reads (variant_file)."""
    if point == DEFAULT:
        return path.format(**wildcards)
    return variant_file(point, path, stage, part, **wildcards)


def literal_nets(point):
    point_config_ = point_config(point)
    return [
        net
        for net in gas_nets(point_config_)
        if point_config_["nets"][net].get("control") == "literal"
    ]


def point_cases(point):
    """The point's theory check under the literal rule at its own lambda_final."""
    lambda_final = float(point_config(point)["gas"]["lambda_final"])
    return point_file(
        point,
        MAGNIFICATION_CASES,
        "magnification_cases",
        "literal",
        control="literal",
        lambda_final=lambda_final,
    )


def point_literal_gases(point):
    return [
        point_file(point, GAS, "train_gas", seed=seed, net=net)
        for seed in SEEDS
        for net in literal_nets(point)
    ]
