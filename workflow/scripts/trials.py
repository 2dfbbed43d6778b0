"""Stage trials: every net's trials of one seed from the left and right starts, from jittered
starts and from the scenario's safe starts, in the simulator."""

import numpy as np

from mcng.common.io import write_columns_csv
from mcng.common.progress import Progress
from mcng.common.seeding import stream_int
from mcng.experiment.trials import seed_trial_starts, trial_outcomes, trial_set_columns
from mcng.learning.gas import NeuralGas
from mcng.learning.sensorimotor import SensorimotorArchitecture, classifier_from_gas
from mcng.pipeline.intermediates import GAS, SENSORIMOTOR, load_intermediate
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
        # "Safe situations" (free space, between obstacles): short trials, one per safe start.
        starts["safe"] = np.array(list(env.scenario.safe_starts.values()))
        max_steps["safe"] = settings["safe_steps"]
    n_trials = sum(len(poses) for poses in starts.values())
    for net, gas_path, sensorimotor_path, trials_path in zip(
            snakemake.params.nets, snakemake.input.gases, snakemake.input.sensorimotor,
            snakemake.output.trials, strict=True):
        prototypes = load_intermediate(gas_path, GAS)["prototypes"]
        gas = NeuralGas.from_prototypes(prototypes)
        # N = the gas's units: an architecture from another net's gas is refused too.
        architecture = SensorimotorArchitecture.from_arrays(
            load_intermediate(sensorimotor_path, SENSORIMOTOR, N=len(prototypes)),
            random_state=stream_int(seed, "choices", net))
        # Columns, not a pandas frame: the job writes them without importing pandas.
        trials = trial_set_columns(env, architecture, classifier_from_gas(gas), starts,
                                   max_steps, depth=snakemake.params.depth,
                                   seed=stream_int(seed, "trials"),
                                   progress=Progress(n_trials, f"{net} seed {seed} trials",
                                                     stream=log))
        write_columns_csv(trials_path, trials)
        _, collided, reached = trial_outcomes(trials)
        log.write(f"{net}: {n_trials} trials, {collided} collided, {reached} reached the goal\n")
