"""Stage train_sensorimotor: competence and evaluation weights of every net's assemblies, for
one seed.

Per net, first the random transitions of the world stage, then further steps with the
configured policy, learning as it goes (see mcng.learning.sensorimotor): in the simulator, or
-- for a sensitivity variant whose online paths are the default's (mcng.pipeline.stages.
REPLAYABLE: a reward variant under the exploration policy), given as the input ``replay`` --
replayed from the default's records under this job's reward.  Each net has its own random
streams, so its file is the same as if it were learned alone.
"""

from mcng.common.io import save_npz
from mcng.common.progress import Progress
from mcng.common.seeding import stream_int
from mcng.learning.sensorimotor import (
    SensorimotorArchitecture,
    learn_random_walk,
    online_arrays,
    recorded_online,
    replay_online,
    train_online,
)
from mcng.pipeline.intermediates import RANDOM_WALK, SENSORIMOTOR, load_intermediate
from mcng.pipeline.situation_maps import situation_maps
from mcng.pipeline.stagelog import stage_log
from mcng.world.reward import RewardConfig
from mcng.world.scenario import load_scenario

seed = int(snakemake.wildcards.seed)
settings = snakemake.params.settings
# Only a sensitivity variant's job has it (workflow/rules/sensitivity.smk).
replays = list(snakemake.input.get("replay") or []) or [None] * len(snakemake.params.maps)
with stage_log(snakemake.log[0]) as log:
    walk = load_intermediate(snakemake.input.walk, RANDOM_WALK)
    # Under this stage's reward: section (the walk records no rewards).
    reward = RewardConfig.from_dict(snakemake.params.world["reward"])
    steps = settings["online_steps"]
    scenario = load_scenario(snakemake.input.scenario)
    maps = situation_maps(snakemake.params.maps, snakemake.input.gases, scenario,
                          snakemake.params.world["robot"])
    for (net, situation_map), replay, output in zip(maps, replays, snakemake.output,
                                                    strict=True):
        architecture = SensorimotorArchitecture(
            situation_map.n_situations, discount=settings["discount"],
            random_state=stream_int(seed, "sensorimotor", net))
        learn_random_walk(architecture, walk, situation_map, reward)
        log.write(f"{net}, seed {seed}: learned {len(walk['actions'])} random transitions\n")
        if replay:
            online = replay_online(architecture,
                                   recorded_online(load_intermediate(replay, SENSORIMOTOR)),
                                   reward)
            if len(online["command"]) != steps:
                raise ValueError(f"{replay}: {len(online['command'])} online steps, this "
                                 f"job's config asks for {steps}")
            log.write(f"{net} online: replayed {len(online['command'])} transitions from "
                      f"{replay} ({settings['policy']}: the path does not depend on the "
                      "reward), rewards recomputed\n")
        else:
            # Imported here: a replay needs no simulator.
            from mcng.world.env import KheperaEnv

            env = KheperaEnv(scenario, terminate_on_collision=True, **snakemake.params.world)
            online = train_online(architecture, env, situation_map.classify, steps,
                                  settings["policy"], seed=stream_int(seed, "online", net),
                                  depth=settings.get("depth", 1),
                                  progress=Progress(steps, f"{net} seed {seed} online",
                                                    stream=log))
        save_npz(output, {**architecture.to_arrays(), **online_arrays(online)})
        visited = int((architecture.visits_.sum(axis=1) > 0).sum())
        log.write(f"{net}: {visited} of {situation_map.n_situations} situations visited\n")
        if steps:
            log.write(f"{net} online: {steps} steps ({settings['policy']}), "
                      f"{int(online['collision'].sum())} collisions\n")
