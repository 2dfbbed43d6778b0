"""Stage entropy_table: Table 1 over all seeds, beside the paper's values, and its verdicts."""

import itertools

import pandas as pd

from mcng.common.io import write_csv
from mcng.experiment.tables import entropy_by_seed, entropy_table, entropy_verdicts
from mcng.experiment.verdicts import verdict_frame
from mcng.pipeline.intermediates import GAS, load_intermediate
from mcng.pipeline.stagelog import stage_log

seeds_and_nets = itertools.product(snakemake.params.seeds, snakemake.params.nets)
with stage_log(snakemake.log[0]) as log:
    records = [
        {"seed": seed, "net": net, **load_intermediate(path, GAS)}
        for (seed, net), path in zip(seeds_and_nets, snakemake.input.gases, strict=True)
    ]
    by_seed = entropy_by_seed(records)
    table = entropy_table(by_seed, pd.read_csv(snakemake.input.paper))
    verdicts = verdict_frame("entropy", entropy_verdicts(by_seed, table))
    write_csv(snakemake.output.by_seed, by_seed)
    write_csv(snakemake.output.table, table)
    write_csv(snakemake.output.verdicts, verdicts)
    log.write(table.to_string() + "\n" + verdicts[["id", "verdict"]].to_string() + "\n")
