"""Stage magnification_check: measured magnification exponents against the theory α(m+1)."""

from mcng.figures.gas import figure_magnification
from mcng.io import save_figure, write_csv
from mcng.magnification import magnification_table
from mcng.stagelog import stage_log

settings = snakemake.params.settings
with stage_log(snakemake.log[0]) as log:
    # The same schedule as the robot's nets (the gas: section of the config).
    table = magnification_table(settings["cases"], random_state=range(settings["replicates"]),
                                **snakemake.params.gas)
    # Per-seed tuples do not fit a CSV cell; the mean and sd columns carry them.
    table = table.drop(columns=["seeds", "alpha_per_seed"])
    write_csv(snakemake.output.table, table)
    save_figure(snakemake.output.figure, figure_magnification(table))
    log.write(table.to_string() + "\n")
