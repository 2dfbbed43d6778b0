"""Stage magnification_check: the measured exponents of every case against the theory α(m+1).

Its figure is the section list's (mcng.report.sections), drawn by the table_figure rule."""

import pandas as pd

from mcng.common.io import write_csv
from mcng.experiment.magnification import magnification_verdicts
from mcng.experiment.verdicts import verdict_frame
from mcng.pipeline.stagelog import stage_log

with stage_log(snakemake.log[0]) as log:
    table = pd.concat([pd.read_csv(path) for path in snakemake.input.cases], ignore_index=True)
    write_csv(snakemake.output.table, table)
    write_csv(snakemake.output.verdicts,
              verdict_frame("magnification", magnification_verdicts(table)))
    log.write(table.to_string() + "\n")
