"""Stage learn_while_acting: every acting net of one seed learns its map and its weights in one
loop in the simulator, from its own views (mcng.learning.acting); no closed set is read.

The random walk is read as an evaluation set only: each copy's winner entropy, and the final
map's win counts, are taken on its views, as a closed-set gas's are.
"""

import numpy as np

from mcng.common.io import save_npz
from mcng.common.progress import Progress
from mcng.common.seeding import stream_int
from mcng.learning.acting import copies_arrays, learn_while_acting, stream_gas
from mcng.learning.sensorimotor import SensorimotorArchitecture, online_arrays
from mcng.pipeline.intermediates import RANDOM_WALK, load_intermediate
from mcng.pipeline.stagelog import stage_log
from mcng.world.env import KheperaEnv
from mcng.world.scenario import load_scenario

seed = int(snakemake.wildcards.seed)
params = snakemake.params
outputs = zip(params.settings.items(), snakemake.output.gases, snakemake.output.sensorimotor,
              snakemake.output.copies, strict=True)
with stage_log(snakemake.log[0]) as log:
    views = load_intermediate(snakemake.input.walk, RANDOM_WALK)["observations"]
    scenario = load_scenario(snakemake.input.scenario)
    for (net, settings), gas_path, sensorimotor_path, copies_path in outputs:
        gas = stream_gas(settings, params.dimension, stream_int(seed, "dimension", net))
        architecture = SensorimotorArchitecture(
            settings["n_units"], discount=params.sensorimotor["discount"],
            eta_min=settings["eta_min"], random_state=stream_int(seed, "sensorimotor", net))
        env = KheperaEnv(scenario, terminate_on_collision=True, **params.world)
        online, copies = learn_while_acting(
            gas, architecture, env, params.life, params.sensorimotor["policy"],
            seed=stream_int(seed, "online", net), checkpoints=params.checkpoints,
            evaluation=views, progress=Progress(params.life, f"{net} seed {seed}", stream=log))
        save_npz(gas_path, {
            "prototypes": gas.prototypes_,
            "winner_counts": np.bincount(gas.winners(views), minlength=gas.n_units),
            "entropy_trace": np.array([(c.steps, c.entropy) for c in copies], dtype=float),
            "control": np.str_(gas.control), "m": np.float64(gas.m_),
            "d_eff": np.float64(gas.d_gp_), "n_units": np.int64(gas.n_units),
            "steps": np.int64(gas.steps), "lambda_final": np.float64(settings["lambda_final"]),
            "capped_fraction": np.float64(gas.capped_fraction_),
            "rate_ratio": np.float64(gas.rate_ratio_), "eps0_scale": np.float64(gas.eps0_scale_),
        })
        save_npz(sensorimotor_path, {**architecture.to_arrays(), **online_arrays(online)})
        save_npz(copies_path, copies_arrays(copies))
        log.write(f"{net}: {params.life} steps lived, {int(online['collision'].sum())} "
                  f"collisions; d_GP {gas.d_gp_:.4f}, m {gas.m_:.4f}; entropy at the "
                  f"checkpoints {[round(c.entropy, 4) for c in copies]}\n")
