"""What each stage reads of the configuration, and which stages' results it reads.

Every rule takes its slice of the config through ``params:``, and Snakemake reruns a job whose
params changed.  So a stage's slice is exactly what its outputs depend on, no more: an edit
then reruns what reads it and nothing else (the random walk does not take the reward, a plain
Neural Gas not the control's constants).  Those slices are defined here, once: the rules'
``params:`` are :func:`stage_params`, and :mod:`mcng.pipeline.sensitivity` compares the same
slices of a variant and of the default config to decide which of the default's results a
variant reads instead of computing its own (:func:`stage_reads`), and which it replays,
learning the default's recorded path again under its own config instead of simulating it
(:func:`path_reads`, less what a stage's recorded path does not read: :data:`REPLAYABLE`).
:data:`UPSTREAM` is the part of the stage graph that decision follows.

Light on purpose (no NumPy or pandas): the workflow imports it when it loads.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from mcng.learning.kinds import kind_name
from mcng.learning.nets import needs_dimension
from mcng.pipeline.config import (
    acting_nets,
    acting_settings,
    closed_gas_nets,
    closed_set_nets,
    curve_checkpoints,
    gas_nets,
    lifetime,
    map_settings,
    net_settings,
    online_learning_settings,
    plain_counterparts,
    sweep_nets,
    theory_check_gas_settings,
)

Config = Mapping[str, Any]
# A stage's job within a seed: the net of a per-net stage, the control rule of a theory-check
# job, None for a stage that runs once per seed or once per run.
Part = str | None


def motion_params(config: Config) -> dict[str, Any]:
    """What a path through the simulator depends on besides its commands: the robot and the
    camera (not the reward, which only evaluates a step once it is made)."""
    return {key: config[key] for key in ("robot", "camera")}


def world_params(config: Config) -> dict[str, Any]:
    """The simulator's settings with the reward, for a stage that evaluates its steps."""
    return {**motion_params(config), "reward": config["reward"]}


def _seeds_and_nets(config: Config) -> dict[str, Any]:
    return {"seeds": [int(seed) for seed in config["seeds"]], "nets": list(sweep_nets(config))}


def _maps(config: Config, nets: list[str] | None = None) -> dict[str, dict[str, Any]]:
    """Every net's map (or ``nets``') as the sensorimotor learning and the trials read it (a
    perfect map's settings are read there; a gas's come in its trained file)."""
    return {net: map_settings(config, net) for net in (nets or sweep_nets(config))}


def _acting_params(config: Config) -> dict[str, Any]:
    """What learning while acting reads: the acting nets' settings, the simulator and reward,
    the online policy and discount, the life and its checkpoints, and (for a controlled net's
    own estimate of d_GP) the dimension stage's settings; nothing without acting nets (the
    stage does not run)."""
    if not acting_nets(config):
        return {}
    return {"settings": {net: acting_settings(config, net) for net in acting_nets(config)},
            "world": world_params(config), "sensorimotor": online_learning_settings(config),
            "life": lifetime(config), "checkpoints": curve_checkpoints(config),
            "dimension": config["dimension"]}


def _curve_params(config: Config) -> dict[str, Any]:
    """What the learning curve reads: the closed-set nets' settings, the acting nets, the
    checkpoints, and what the learning and the trials read; nothing without acting nets."""
    if not acting_nets(config):
        return {}
    return {"closed": {net: net_settings(config, net) for net in config["learning_curve"]["nets"]},
            "acting": acting_nets(config), "checkpoints": curve_checkpoints(config),
            "world": world_params(config), "sensorimotor": online_learning_settings(config),
            "trials": {key: config["trials"][key] for key in ("max_steps", "jitter")},
            "depth": config["sensorimotor"]["depth"]}


# The rules' params: each stage's slice of the config, for one part (see Part).
STAGE_PARAMS: dict[str, Callable[[Config, Part], dict[str, Any]]] = {
    # The walk records the path, the views and the collisions; train_sensorimotor evaluates
    # them under its own reward.
    "collect": lambda config, _: {"world": motion_params(config),
                                  "settings": config["collect"]},
    "dimension": lambda config, _: {"settings": config["dimension"]},
    # One job per seed trains every net, and one learns every net's architecture: a job's
    # start-up (Python, numba and its cache) would otherwise cost about as much as a net's
    # training.  A net's settings are its own: a plain NG's hold none of the control's.
    # A perfect map has no gas: the gas stages and the sensory representation's tables take
    # the gases only (gas_nets).
    "train_gas": lambda config, _: {"settings": {net: net_settings(config, net)
                                                 for net in closed_gas_nets(config)}},
    "train_sensorimotor": lambda config, _: {"maps": _maps(config, closed_set_nets(config)),
                                             "world": world_params(config),
                                             "settings": online_learning_settings(config)},
    "trials": lambda config, _: {"maps": _maps(config), "world": world_params(config),
                                 "settings": config["trials"],
                                 "depth": config["sensorimotor"]["depth"]},
    # The planner's depth by the rule on the scene alone (mcng.experiment.planner_criterion):
    # the simulator's motion (no camera: the perfect planner reads the pose), the evaluation,
    # the planner's discount and the trials' starts and length; nothing of a net, nor the
    # configured depth, which the report compares with the result.
    "planner_criterion": lambda config, _: {
        "robot": config["robot"], "reward": config["reward"],
        "discount": config["sensorimotor"]["discount"],
        "trials": {key: config["trials"][key] for key in ("max_steps", "jitter")},
        "seeds": [int(seed) for seed in config["seeds"]]},
    # The acting nets' map and weights, learned in one loop (mcng.learning.acting).
    "learn_while_acting": lambda config, _: _acting_params(config),
    # Every net of the curve tried at every checkpoint of its life: the closed-set nets
    # retrained on the walk's first steps, the acting nets from their copies.
    "learning_curve": lambda config, _: _curve_params(config),
    # Table 1 and the entropy claims are the closed-set gases' (an acting net's entropy over
    # its life is the learning curve's).
    "entropy_table": lambda config, _: {"seeds": [int(seed) for seed in config["seeds"]],
                                        "nets": closed_gas_nets(config)},
    "behaviour_table": lambda config, _: {**_seeds_and_nets(config),
                                          "gas_nets": gas_nets(config),
                                          "robot": config["robot"],
                                          "fields": config["camera"]["receptive_fields"],
                                          "behaviour": config["behaviour"]},
    "sensory_statistics": lambda config, _: {
        "seeds": [int(seed) for seed in config["seeds"]],
        "references": plain_counterparts(config),
        # How each gas's claim is worded and adjusted (mcng.learning.kinds.NET_KINDS).
        "kinds": {net: kind_name(net_settings(config, net)) for net in gas_nets(config)},
        "figure_nets": gas_nets(config, with_sweep=False),
        "settings": config["situations"], "body_diameter": config["robot"]["body_diameter"]},
    "magnification_cases": lambda config, control: {
        "cases": config["magnification"]["cases"],
        "replicates": config["magnification"]["replicates"],
        # The robot nets' schedule (the gas: section), ending at the job's lambda_final.
        "gas": theory_check_gas_settings(config, control)},
    "claims": lambda _config, _: {},
}

# Config keys that name a file a stage reads (an input:, not a param: Snakemake tracks a file
# by its modification time, and two configs naming different files read different worlds).
STAGE_FILES: dict[str, tuple[str, ...]] = {
    "collect": ("scenario",),
    "train_sensorimotor": ("scenario",),
    "learn_while_acting": ("scenario",),
    "learning_curve": ("scenario",),
    "trials": ("scenario",),
    "planner_criterion": ("scenario",),
    "behaviour_table": ("scenario",),
    "sensory_statistics": ("scenario",),
}

# Params a stage's *path* does not read, given the stage's reads (its slice of the config): a
# stage that records a path through the simulator and learns along it can take another config's
# recorded path where the two differ only here, and learn it again under its own values instead
# of simulating it.  Under the exploration policy train_sensorimotor's online steps (the poses,
# views, situations, commands, collisions and resets) do not depend on the reward: the policy
# picks the least-tried command, drawing its seeded generator only on ties of the visit counts,
# and the visit counts follow from the path alone (mcng.learning.sensorimotor.replay_online).  The
# reactive policy picks by the learned evaluation, so its path reads the reward.
REPLAYABLE: dict[str, Callable[[Mapping[str, Any]], tuple[tuple[str, str], ...]]] = {
    "train_sensorimotor": lambda reads: (
        (("world", "reward"),) if reads["settings"]["policy"] == "exploration" else ()),
}


def stage_params(config: Config, stage: str, part: Part = None) -> dict[str, Any]:
    """The ``params:`` of ``stage``'s job for ``part``."""
    return STAGE_PARAMS[stage](config, part)


def stage_reads(config: Config, stage: str, part: Part = None) -> dict[str, Any]:
    """Everything of ``config`` that ``stage``'s result for ``part`` depends on: its params
    and the files the config names for it."""
    reads = {key: dict(value) if isinstance(value, Mapping) else value
             for key, value in stage_params(config, stage, part).items()}
    reads.update({key: config[key] for key in STAGE_FILES.get(stage, ())})
    return reads


def path_reads(config: Config, stage: str, part: Part = None) -> dict[str, Any]:
    """What the path ``stage``'s result records depends on: :func:`stage_reads` less what the
    path does not read (:data:`REPLAYABLE`; all of it for a stage without a replayable path)."""
    reads = stage_reads(config, stage, part)
    for param, key in REPLAYABLE.get(stage, lambda _: ())(reads):
        reads[param].pop(key)
    return reads


def reads_dimension(config: Config) -> bool:
    """Whether a net of the gas job reads d_GP (only controlled nets do)."""
    return any(needs_dimension(net_settings(config, net)) for net in gas_nets(config))


def _curve_upstream(config: Config) -> list[tuple[str, Part]]:
    """What the learning curve reads: the walk, the closed-set nets' gases and weights, the
    acting nets' copies, and d_GP where a controlled closed-set net is retrained; nothing
    without acting nets."""
    if not acting_nets(config):
        return []
    stages = ["collect", "train_gas", "train_sensorimotor", "learn_while_acting"]
    return [(stage, None) for stage in stages + (["dimension"] if reads_dimension(config)
                                                 else [])]


# The stages whose results a stage reads, for one part (of the same seed, or of every seed).
UPSTREAM: dict[str, Callable[[Config, Part], list[tuple[str, Part]]]] = {
    "collect": lambda config, _: [],
    "dimension": lambda config, _: [("collect", None)],
    # Only controlled nets read d_GP.
    "train_gas": lambda config, _: [("collect", None)] + (
        [("dimension", None)] if reads_dimension(config) else []),
    "train_sensorimotor": lambda config, _: [("collect", None), ("train_gas", None)],
    "trials": lambda config, _: [("train_gas", None), ("train_sensorimotor", None)] + (
        [("learn_while_acting", None)] if acting_nets(config) else []),
    # The acting stages run only with acting nets (they read nothing otherwise).
    "learn_while_acting": lambda config, _: [("collect", None)] if acting_nets(config) else [],
    "learning_curve": lambda config, _: _curve_upstream(config),
    "planner_criterion": lambda config, _: [],
    "entropy_table": lambda config, _: [("train_gas", None)],
    "behaviour_table": lambda config, _: [("trials", None), ("train_gas", None)],
    "sensory_statistics": lambda config, _: [("collect", None), ("train_gas", None)],
    "magnification_cases": lambda config, _: [],
    "claims": lambda config, _: [("entropy_table", None), ("behaviour_table", None),
                                 ("sensory_statistics", None)] + [
        ("magnification_cases", control) for control in config["magnification"]["controls"]],
}
