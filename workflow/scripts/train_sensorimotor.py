"""Stage train_sensorimotor: competence and evaluation weights of one net's assemblies.

First the random transitions of the world stage, then further steps with the configured policy,
learning as it goes (see mcng.learning.sensorimotor): in the simulator, or -- for a sensitivity
variant whose online path is the default's (mcng.pipeline.stages.REPLAYABLE: a reward variant under
the exploration policy), given as the input ``replay`` -- replayed from the default's record under
this job's reward.
"""

from mcng.common.io import save_npz
from mcng.common.progress import Progress
from mcng.common.seeding import stream_int
from mcng.learning.gas import NeuralGas
from mcng.learning.sensorimotor import (
    SensorimotorArchitecture,
    classifier_from_gas,
    learn_random_walk,
    online_arrays,
    recorded_online,
    replay_online,
    train_online,
)
from mcng.pipeline.intermediates import GAS, RANDOM_WALK, SENSORIMOTOR, load_intermediate
from mcng.pipeline.stagelog import stage_log
from mcng.world.reward import RewardConfig

seed = int(snakemake.wildcards.seed)
net = snakemake.wildcards.net
settings = snakemake.params.settings
# Only a sensitivity variant's job has it (workflow/rules/sensitivity.smk).
replay = snakemake.input.get("replay")
with stage_log(snakemake.log[0]) as log:
    walk = load_intermediate(snakemake.input.walk, RANDOM_WALK)
    gas = NeuralGas.from_prototypes(load_intermediate(snakemake.input.gas, GAS)["prototypes"])
    architecture = SensorimotorArchitecture(
        gas.n_units, discount=settings["discount"],
        random_state=stream_int(seed, "sensorimotor", net))
    # Under this stage's reward: section (a reward variant reuses the default's walk).
    reward = RewardConfig.from_dict(snakemake.params.world["reward"])
    learn_random_walk(architecture, walk, gas, reward)
    log.write(f"{net}, seed {seed}: learned {len(walk['actions'])} random transitions\n")
    steps = settings["online_steps"]
    if replay:
        online = replay_online(architecture,
                               recorded_online(load_intermediate(replay, SENSORIMOTOR)), reward)
        if len(online["command"]) != steps:
            raise ValueError(f"{replay}: {len(online['command'])} online steps, this job's "
                             f"config asks for {steps}")
        log.write(f"online: replayed {len(online['command'])} transitions from {replay} "
                  f"({settings['policy']}: the path does not depend on the reward), "
                  "rewards recomputed\n")
    else:
        # Imported here: a replay needs no simulator (OpenCV's, pymunk's and Gymnasium's
        # imports are 0.25-0.35 CPU s, a third of a replaying job).
        from mcng.world.env import KheperaEnv

        env = KheperaEnv(snakemake.input.scenario, terminate_on_collision=True,
                         **snakemake.params.world)
        online = train_online(architecture, env, classifier_from_gas(gas), steps,
                              settings["policy"], seed=stream_int(seed, "online", net),
                              depth=settings.get("depth", 1),
                              progress=Progress(steps, f"{net} seed {seed} online", stream=log))
    save_npz(snakemake.output[0], {**architecture.to_arrays(), **online_arrays(online)})
    if steps:
        log.write(f"online: {steps} steps ({settings['policy']}), "
                  f"{int(online['collision'].sum())} collisions\n")
