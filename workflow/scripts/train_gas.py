"""Stage train_gas: one net (NG or magnification-controlled NG) on one seed's sensory vectors."""

import numpy as np

from mcng.gas import NeuralGas, information_optimal_exponent
from mcng.intermediates import DIMENSION, RANDOM_WALK, load_intermediate
from mcng.io import save_npz
from mcng.progress import Progress
from mcng.seeding import stream_int
from mcng.stagelog import stage_log

seed = int(snakemake.wildcards.seed)
net = snakemake.wildcards.net
settings = dict(snakemake.params.settings)
with stage_log(snakemake.log[0]) as log:
    observations = load_intermediate(snakemake.input.walk, RANDOM_WALK)["observations"]
    # m and d_eff are not NeuralGas settings of the net but follow from control and d_GP.
    explicit_m = settings.pop("m", None)
    m, d_eff = 0.0, None
    if settings.pop("magnification_control"):
        d_eff = float(load_intermediate(snakemake.input.dimension, DIMENSION)["dimension"])
        m = information_optimal_exponent(d_eff) if explicit_m is None else explicit_m
    log.write(f"{net}, seed {seed}: m = {m:.4f}, d_eff = {d_eff}, {settings}\n")
    # Nets of one size share the random stream (initial prototypes, the order of the inputs),
    # so that NG and mcNG differ by the control alone: a paired comparison.
    stream = stream_int(seed, "gas", f"{settings['n_units']} units")
    gas = NeuralGas(m=m, d_eff=d_eff, random_state=stream, **settings)
    gas.fit(observations, progress=Progress(settings["steps"], f"{net} seed {seed}", stream=log))
    save_npz(snakemake.output[0], {
        "prototypes": gas.prototypes_,
        "winner_counts": gas.winner_counts_,
        "entropy_trace": gas.entropy_trace_,
        "m": np.float64(m),
        "d_eff": np.float64(np.nan if d_eff is None else d_eff),
        "n_units": np.int64(gas.n_units),
        "steps": np.int64(gas.steps),
    })
    log.write(f"final winner entropy {gas.winner_entropy(observations):.5f} nats "
              f"(H_max = {np.log(gas.n_units):.5f})\n")
