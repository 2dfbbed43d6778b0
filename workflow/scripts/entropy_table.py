"""Stage entropy_table: Table 1 over all seeds, beside the paper's values."""

import itertools

import pandas as pd

from mcng.io import load_npz, write_csv
from mcng.tables import entropy_by_seed, entropy_table

controlled = snakemake.params.nets
seeds_and_nets = itertools.product(snakemake.params.seeds, controlled)
records = [
    {"seed": seed, "net": net, "magnification_control": controlled[net], **load_npz(path)}
    for (seed, net), path in zip(seeds_and_nets, snakemake.input.gases, strict=True)
]
with open(snakemake.log[0], "w", encoding="utf-8") as log:
    by_seed = entropy_by_seed(records)
    table = entropy_table(by_seed, pd.read_csv(snakemake.input.paper))
    write_csv(snakemake.output.by_seed, by_seed)
    write_csv(snakemake.output.table, table)
    log.write(table.to_string() + "\n")
