"""Stage train_gas: one net (NG or magnification-controlled NG) on one seed's sensory vectors."""

import json

import numpy as np

from mcng.gas import NeuralGas, information_optimal_exponent
from mcng.io import load_npz, save_npz
from mcng.progress import Progress
from mcng.seeding import stream_int

seed = int(snakemake.wildcards.seed)
net = snakemake.wildcards.net
settings = dict(snakemake.params.settings)
with open(snakemake.log[0], "w", encoding="utf-8") as log:
    observations = load_npz(snakemake.input.walk)["observations"]
    # m and d_eff are not NeuralGas settings of the net but follow from control and d_GP.
    explicit_m = settings.pop("m", None)
    m, d_eff = 0.0, None
    if settings.pop("magnification_control"):
        with open(snakemake.input.dimension, encoding="utf-8") as handle:
            d_eff = json.load(handle)["dimension"]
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
