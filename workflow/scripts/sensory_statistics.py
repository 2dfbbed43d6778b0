"""Stage sensory_statistics: clearance and situations of the random walks, and where every
net's prototypes sit on the clearance scale (see mcng.experiment.situations)."""

import itertools

import numpy as np
import pandas as pd

from mcng.common.io import save_figure, write_csv
from mcng.experiment.situations import (
    clearance,
    clearance_histogram,
    placement_table,
    prototype_placement,
    representation_table,
    representation_verdicts,
    sensory_table,
)
from mcng.experiment.verdicts import verdict_frame
from mcng.pipeline.intermediates import GAS, RANDOM_WALK, load_intermediate
from mcng.pipeline.stagelog import stage_log
from mcng.report.figures.situations import figure_sensory_statistics
from mcng.world.scenario import load_scenario

params = snakemake.params
settings = params.settings
with stage_log(snakemake.log[0]) as log:
    scenario = load_scenario(snakemake.input.scenario)
    radius = params.body_diameter / 2.0
    walks = {seed: load_intermediate(path, RANDOM_WALK)
             for seed, path in zip(params.seeds, snakemake.input.walks, strict=True)}
    clearances = {seed: clearance(scenario, walk["poses"], radius)
                  for seed, walk in walks.items()}
    records = [
        {"seed": seed, "net": net, "prototypes": load_intermediate(path, GAS)["prototypes"],
         "observations": walks[seed]["observations"], "clearance": clearances[seed]}
        for (seed, net), path in zip(itertools.product(params.seeds, params.references),
                                     snakemake.input.gases, strict=True)
    ]
    sensory = sensory_table(scenario, walks, radius, settings)
    pooled = np.concatenate(list(clearances.values()))
    histogram = clearance_histogram(pooled, settings["histogram_edges"])
    by_seed = placement_table(records, settings["near"])
    table = representation_table(by_seed, params.references, kinds=params.kinds)
    write_csv(snakemake.output.sensory, sensory)
    write_csv(snakemake.output.histogram, histogram)
    write_csv(snakemake.output.by_seed, by_seed)
    write_csv(snakemake.output.table, table)
    write_csv(snakemake.output.verdicts,
              verdict_frame("representation", representation_verdicts(table, params.kinds)))
    # The figure's units: every seed's prototypes of the configured nets.
    units = {net: np.concatenate([
        prototype_placement(r["prototypes"], r["observations"], r["clearance"],
                            settings["near"])["median_clearance"].to_numpy()
        for r in records if r["net"] == net]) for net in params.figure_nets}
    save_figure(snakemake.output.figure, figure_sensory_statistics(
        pooled, units, sensory, settings["near"], np.asarray(settings["histogram_edges"])))
    log.write(pd.concat([sensory.mean(numeric_only=True)]).to_string() + "\n"
              + table.to_string() + "\n")
