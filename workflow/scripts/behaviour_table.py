"""Stage behaviour_table: behaviour statistics over all seeds and starts, and claim verdicts."""

import itertools

import pandas as pd

from mcng.behaviour import behaviour_table, claim_verdicts, load_claims, trial_metrics_frame
from mcng.intermediates import load_trials
from mcng.io import write_csv
from mcng.stagelog import stage_log

seeds_and_nets = itertools.product(snakemake.params.seeds, snakemake.params.nets)
with stage_log(snakemake.log[0]) as log:
    trials = pd.concat(
        [load_trials(path).assign(seed=seed, net=net)
         for (seed, net), path in zip(seeds_and_nets, snakemake.input.trials, strict=True)],
        ignore_index=True)
    metrics = trial_metrics_frame(trials)
    table = behaviour_table(metrics)
    # Trials of one seed share its trained maps: the per-seed rows show how much maps vary.
    by_seed = behaviour_table(metrics, by=("net", "side", "seed"))
    verdicts = claim_verdicts(table, metrics, load_claims(snakemake.input.claims))
    write_csv(snakemake.output.metrics, metrics)
    write_csv(snakemake.output.table, table)
    write_csv(snakemake.output.by_seed, by_seed)
    write_csv(snakemake.output.claims, verdicts)
    log.write(f"{len(metrics)} trials\n{table.to_string()}\n"
              f"{verdicts[['id', 'verdict']].to_string()}\n")
