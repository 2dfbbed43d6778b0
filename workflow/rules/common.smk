# Configuration checks and helpers shared by every stage.
import os
import sys

# The library next to this Snakefile, even where another copy of mcng is installed.
sys.path.insert(0, os.path.join(workflow.basedir, "src"))

from snakemake.exceptions import WorkflowError

from mcng.config import ConfigError, base_net, net_settings, sweep_nets, validate_config
from mcng.sources import file_sources

try:
    validate_config(config, os.path.join(workflow.basedir, "workflow/schemas/config.schema.yaml"))
except ConfigError as error:
    # Refuse before any job is planned, so nothing already computed is touched.
    raise WorkflowError(str(error)) from None

SEEDS = [int(seed) for seed in config["seeds"]]
# Every trained net (with the sweep's size variants); the figures show the configured ones.
NETS = list(sweep_nets(config))
FIGURE_NETS = list(config["nets"])
SWEEP = bool(config["sweep"]["n_units"])
FIGURE_SEED = SEEDS[0]


wildcard_constraints:
    seed=r"\d+",
    net="|".join(NETS),


def code(script):
    """A stage's script and every library file it imports, transitively.

    Listed under input:, they make an edit of the stage's code rerun the stage (Snakemake
    itself tracks a script: file by modification time only, and library files not at all).
    """
    path = os.path.join(workflow.basedir, "workflow", "scripts", f"{script}.py")
    return sorted(os.path.relpath(source) for source in file_sources(path))


def world_params():
    """The simulator's settings, as plain values (params: trigger reruns when they change)."""
    return {key: config[key] for key in ("robot", "camera", "reward")}


def net_params(wildcards):
    return net_settings(config, wildcards.net)


def dimension_input(wildcards):
    """Only controlled nets read d_GP, so the dimension stage does not rerun the plain NG."""
    settings = net_settings(config, wildcards.net)
    if settings["magnification_control"]:
        return DIMENSION.format(seed=wildcards.seed)
    return []


RANDOM_WALK = "data/raw/seed{seed}/random_walk.npz"
DIMENSION = "data/interim/seed{seed}/dimension.json"
GAS = "data/interim/seed{seed}/gas_{net}.npz"
SENSORIMOTOR = "data/interim/seed{seed}/sensorimotor_{net}.npz"
TRIALS = "data/processed/seed{seed}/trials_{net}.csv"
