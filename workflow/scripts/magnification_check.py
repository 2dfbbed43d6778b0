"""Stage magnification_check: the measured exponents of every case against the theory α(m+1)."""

import pandas as pd

from mcng.figures.gas import figure_magnification
from mcng.io import save_figure, write_csv
from mcng.stagelog import stage_log

with stage_log(snakemake.log[0]) as log:
    table = pd.concat([pd.read_csv(path) for path in snakemake.input.cases], ignore_index=True)
    write_csv(snakemake.output.table, table)
    save_figure(snakemake.output.figure, figure_magnification(table))
    log.write(table.to_string() + "\n")
