"""Stage learning_curve: every net of the curve of one seed tried at each checkpoint of its
life (mcng.experiment.curve_trials): the closed-set nets on their walk's first steps, the
acting nets from their copies."""

from mcng.common.io import write_columns_csv
from mcng.common.progress import Progress
from mcng.experiment.curve_rows import CLOSED_SET, PER_SEED_COLUMNS, SIDES, WHILE_ACTING
from mcng.experiment.curve_trials import acting_state, closed_set_state, curve_rows
from mcng.experiment.trials import seed_trial_starts
from mcng.learning.acting import copies_from_arrays
from mcng.learning.kinds import has_gas
from mcng.learning.sensorimotor import recorded_online
from mcng.pipeline.intermediates import (
    ACTING_COPIES,
    DIMENSION,
    GAS,
    RANDOM_WALK,
    SENSORIMOTOR,
    load_intermediate,
)
from mcng.pipeline.stagelog import stage_log
from mcng.world.env import KheperaEnv

seed = int(snakemake.wildcards.seed)
params = snakemake.params
inputs = snakemake.input
with stage_log(snakemake.log[0]) as log:
    walk = load_intermediate(inputs.walk, RANDOM_WALK)
    d_gp = (float(load_intermediate(inputs.dimension, DIMENSION)["dimension"])
            if inputs.dimension else None)
    env = KheperaEnv(inputs.scenario, terminate_on_collision=True, **params.world)
    all_starts = seed_trial_starts(env.scenario, params.trials["jitter"],
                                   env.robot_config.radius, seed)
    starts = {side: all_starts[side] for side in SIDES}
    # The gases' trained files, in the order of the curve's closed-set nets that have one.
    trained = dict(zip([net for net, settings in params.closed.items() if has_gas(settings)],
                       inputs.closed_gases, strict=True))
    tried = {"max_steps": params.trials["max_steps"], "depth": params.depth}
    rows, done = [], 0
    progress = Progress(len(params.closed) + len(params.acting), f"seed {seed} learning curve",
                        stream=log)
    for (net, settings), path in zip(params.closed.items(), inputs.closed_sensorimotor,
                                     strict=True):
        online = recorded_online(load_intermediate(path, SENSORIMOTOR))
        prototypes = (load_intermediate(trained[net], GAS)["prototypes"] if net in trained
                      else None)
        states = [closed_set_state(net, settings, steps, walk, prototypes, online, seed, d_gp,
                                   params.world, params.sensorimotor["discount"], env.scenario)
                  for steps in params.checkpoints]
        rows += curve_rows(env, states, net, CLOSED_SET, seed, walk, starts, **tried)
        done += 1
        progress.update(done)
    for net, sensorimotor_path, copies_path in zip(params.acting, inputs.acting_sensorimotor,
                                                   inputs.acting_copies, strict=True):
        online = recorded_online(load_intermediate(sensorimotor_path, SENSORIMOTOR))
        states = [acting_state(copy.prototypes, copy.architecture, copy.steps, online)
                  for copy in copies_from_arrays(load_intermediate(copies_path, ACTING_COPIES))]
        rows += curve_rows(env, states, net, WHILE_ACTING, seed, walk, starts, **tried)
        done += 1
        progress.update(done)
    progress.close()
    write_columns_csv(snakemake.output[0], {key: [row[key] for row in rows]
                                           for key in PER_SEED_COLUMNS})
    for row in rows:
        log.write(f"{row['net']} at {row['steps']} steps, {row['side']}: "
                  f"{row['collisions']}/{row['trials']} collided\n")
