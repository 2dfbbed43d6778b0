"""Stage behaviour_table: behaviour over seeds and starts, Figure 3 counted, claim verdicts."""

import itertools

import pandas as pd

from mcng.common.io import write_csv
from mcng.experiment.behaviour import (
    behaviour_table,
    claim_verdicts,
    figure3_counts,
    free_space_assemblies,
    load_claims,
    load_figure3,
    trial_metrics_frame,
)
from mcng.experiment.verdicts import verdict_frame
from mcng.pipeline.intermediates import GAS, load_intermediate, load_trials
from mcng.pipeline.stagelog import stage_log
from mcng.world.scenario import load_scenario

params = snakemake.params
with stage_log(snakemake.log[0]) as log:
    # Refused here, before any work, if malformed or naming a net this run does not train.
    claims = load_claims(snakemake.input.claims, nets=params.nets)
    figure3 = load_figure3(snakemake.input.claims, nets=params.nets)
    keys = list(itertools.product(params.seeds, params.nets))
    trials = pd.concat([load_trials(path).assign(seed=seed, net=net)
                        for (seed, net), path in zip(keys, snakemake.input.trials, strict=True)],
                       ignore_index=True)
    azimuths = [field["azimuth_deg"] for field in params.fields]
    # Which assemblies code free space, read from the gases' prototypes (a perfect map has
    # none: its near_free_space_share stays empty).
    free_space = {key: free_space_assemblies(load_intermediate(path, GAS)["prototypes"],
                                             azimuths, params.behaviour["free_space_front_max"])
                  for key, path in zip(itertools.product(params.seeds, params.gas_nets),
                                       snakemake.input.gases, strict=True)}
    robot = {"step_length": params.robot["step_length"],
             "radius": params.robot["body_diameter"] / 2.0, "turn_deg": params.robot["turn_deg"]}
    metrics = trial_metrics_frame(trials, load_scenario(snakemake.input.scenario), robot,
                                  free_space, params.behaviour["near"],
                                  params.behaviour["onset_turns"])
    table = behaviour_table(metrics)
    by_seed = behaviour_table(metrics, by=("net", "side", "seed"))
    counts = figure3_counts(metrics, figure3)
    verdicts = verdict_frame("behaviour", claim_verdicts(metrics, claims).to_dict("records"))
    write_csv(snakemake.output.metrics, metrics)
    write_csv(snakemake.output.table, table)
    write_csv(snakemake.output.by_seed, by_seed)
    write_csv(snakemake.output.figure3, counts)
    write_csv(snakemake.output.verdicts, verdicts)
    log.write(f"{len(metrics)} trials\n{table.to_string()}\n{counts.to_string()}\n"
              f"{verdicts[['id', 'verdict']].to_string()}\n")
