"""Stage contrast_table: per grid variant, side and controlled net the seed-paired difference
in collision rate against its plain net, and the range over which it is below zero
(mcng.experiment.contrast)."""

import pandas as pd

from mcng.common.io import write_csv
from mcng.experiment.contrast import (
    contrast_pairs,
    contrast_ranges,
    contrast_table,
    seed_difference_table,
)
from mcng.pipeline.sensitivity import grid_coordinates
from mcng.pipeline.stagelog import stage_log

with stage_log(snakemake.log[0]) as log:
    # The grid's names and values only; its variants' merged configs are not needed here.
    coordinates = grid_coordinates({"sensitivity": {"grid": snakemake.params.grid}})
    by_seed = {name: pd.read_csv(path)
               for name, path in zip(coordinates, snakemake.input.by_seed, strict=True)}
    pairs = contrast_pairs(snakemake.params.counterparts)
    differences = seed_difference_table(by_seed, coordinates, pairs)
    table = contrast_table(by_seed, differences, pairs)
    ranges = contrast_ranges(table, differences)
    write_csv(snakemake.output.table, table)
    write_csv(snakemake.output.summary, ranges)
    log.write("\n".join(ranges["summary"]) + "\n")
