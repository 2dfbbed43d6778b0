"""Stage train_gas: every gas (plain NG, under a control rule, or weighted by utility) on one
seed's sensory vectors."""

import numpy as np

from mcng.common.io import save_npz
from mcng.common.progress import Progress
from mcng.common.seeding import stream_int
from mcng.learning.nets import build_gas, fit_inputs, needs_dimension
from mcng.pipeline.intermediates import DIMENSION, RANDOM_WALK, load_intermediate
from mcng.pipeline.stagelog import stage_log

seed = int(snakemake.wildcards.seed)
nets = dict(snakemake.params.settings)
with stage_log(snakemake.log[0]) as log:
    walk = load_intermediate(snakemake.input.walk, RANDOM_WALK)
    observations = walk["observations"]
    d_gp = None
    if snakemake.input.dimension:
        d_gp = float(load_intermediate(snakemake.input.dimension, DIMENSION)["dimension"])
    for (net, settings), output in zip(nets.items(), snakemake.output, strict=True):
        settings = dict(settings)
        # Nets of one size share the random stream (initial prototypes, the order of the
        # inputs), so that NG and mcNG differ by the control alone: a paired comparison.
        stream = stream_int(seed, "gas", f"{settings['n_units']} units")
        gas = build_gas(settings, d_gp if needs_dimension(settings) else None, stream)
        log.write(f"{net}, seed {seed}: control {gas.control}, m = {gas.m:.4f}, "
                  f"d_eff = {gas.d_eff}, {settings}\n")
        gas.fit(observations, **fit_inputs(settings, walk),
                progress=Progress(settings["steps"], f"{net} seed {seed}", stream=log))
        save_npz(output, {
            "prototypes": gas.prototypes_,
            "winner_counts": gas.winner_counts_,
            "entropy_trace": gas.entropy_trace_,
            "control": np.str_(gas.control),
            "m": np.float64(gas.m),
            "d_eff": np.float64(np.nan if gas.d_eff is None else gas.d_eff),
            "n_units": np.int64(gas.n_units),
            "steps": np.int64(gas.steps),
            "lambda_final": np.float64(gas.lambda_final),
            "capped_fraction": np.float64(gas.capped_fraction_),
            "rate_ratio": np.float64(gas.rate_ratio_),
            "eps0_scale": np.float64(gas.eps0_scale_),
        })
        log.write(f"{net}: final winner entropy {gas.winner_entropy(observations):.5f} nats "
                  f"(H_max = {np.log(gas.n_units):.5f}); capped steps "
                  f"{gas.capped_fraction_:.4%}, geometric mean rate / eps(t) "
                  f"{gas.rate_ratio_:.3f}\n")
