"""Stage entropy_table: Table 1 over all seeds, beside the paper's values."""

import itertools

import pandas as pd

from mcng.intermediates import GAS, load_intermediate
from mcng.io import write_csv
from mcng.stagelog import stage_log
from mcng.tables import entropy_by_seed, entropy_table

seeds_and_nets = itertools.product(snakemake.params.seeds, snakemake.params.nets)
with stage_log(snakemake.log[0]) as log:
    records = [
        {"seed": seed, "net": net, **load_intermediate(path, GAS)}
        for (seed, net), path in zip(seeds_and_nets, snakemake.input.gases, strict=True)
    ]
    by_seed = entropy_by_seed(records)
    table = entropy_table(by_seed, pd.read_csv(snakemake.input.paper))
    write_csv(snakemake.output.by_seed, by_seed)
    write_csv(snakemake.output.table, table)
    log.write(table.to_string() + "\n")
