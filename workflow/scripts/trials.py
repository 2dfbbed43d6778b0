"""Stage trials: every net's trials of one seed from the left and right starts, from jittered
starts and from the scenario's safe starts, in the simulator."""

import numpy as np

from mcng.common.io import write_columns_csv
from mcng.common.progress import Progress
from mcng.common.seeding import stream_int
from mcng.experiment.approach import safe_trial_steps
from mcng.experiment.trials import (
    chosen_trial_columns,
    reactive_chooser,
    seed_trial_starts,
    trial_outcomes,
)
from mcng.learning.sensorimotor import SensorimotorArchitecture
from mcng.pipeline.intermediates import SENSORIMOTOR, load_intermediate
from mcng.pipeline.situation_maps import situation_maps
from mcng.pipeline.stagelog import stage_log
from mcng.world.env import KheperaEnv

seed = int(snakemake.wildcards.seed)
settings = snakemake.params.settings
with stage_log(snakemake.log[0]) as log:
    env = KheperaEnv(snakemake.input.scenario, terminate_on_collision=True,
                     **snakemake.params.world)
    # The starts depend on the seed only, so every net is tried from the same poses.
    starts = seed_trial_starts(env.scenario, settings["jitter"], env.robot_config.radius, seed)
    max_steps = {side: settings["max_steps"] for side in starts}
    if env.scenario.safe_starts:
        # "Safe situations" (free space, between obstacles): one trial per safe start, long
        # enough that driving straight collides from every one.
        starts["safe"] = np.array(list(env.scenario.safe_starts.values()))
        max_steps["safe"] = safe_trial_steps(env.scenario, env.robot_config.step_length,
                                             env.robot_config.radius, settings["safe_margin"])
        log.write(f"safe trials: {max_steps['safe']} steps\n")
    n_trials = sum(len(poses) for poses in starts.values())
    maps = situation_maps(snakemake.params.maps, snakemake.input.gases, env.scenario,
                          snakemake.params.world["robot"])
    for (net, situation_map), sensorimotor_path, trials_path in zip(
            maps, snakemake.input.sensorimotor, snakemake.output.trials, strict=True):
        # N = the map's situations: an architecture from another net's map is refused too.
        architecture = SensorimotorArchitecture.from_arrays(
            load_intermediate(sensorimotor_path, SENSORIMOTOR, N=situation_map.n_situations),
            random_state=stream_int(seed, "choices", net))
        # Columns, not a pandas frame: the job writes them without importing pandas.
        trials = chosen_trial_columns(env, reactive_chooser(architecture, snakemake.params.depth),
                                      situation_map.classify, starts, max_steps,
                                      seed=stream_int(seed, "trials"),
                                      progress=Progress(n_trials, f"{net} seed {seed} trials",
                                                        stream=log))
        write_columns_csv(trials_path, trials)
        _, collided, reached = trial_outcomes(trials)
        log.write(f"{net}: {n_trials} trials, {collided} collided, {reached} reached the goal\n")
