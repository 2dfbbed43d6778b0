"""Stage sweep_table: entropy and collision rate against the number of neurons."""

import pandas as pd

from mcng.figures.sweep import figure_sweep
from mcng.io import save_figure, write_csv
from mcng.stagelog import stage_log
from mcng.sweep import sweep_answer, sweep_table

with stage_log(snakemake.log[0]) as log:
    table = sweep_table(pd.read_csv(snakemake.input.by_seed),
                        pd.read_csv(snakemake.input.metrics), snakemake.params.base_nets)
    write_csv(snakemake.output.table, table)
    save_figure(snakemake.output.figure, figure_sweep(table))
    log.write(table.to_string() + "\n" + sweep_answer(table) + "\n")
