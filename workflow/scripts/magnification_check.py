"""Stage magnification_check: the measured exponents of every case against the theory α(m+1).

Its figure is the section list's (mcng.report_sections), drawn by the table_figure rule."""

import pandas as pd

from mcng.io import write_csv
from mcng.magnification import magnification_verdicts
from mcng.stagelog import stage_log
from mcng.verdicts import verdict_frame

with stage_log(snakemake.log[0]) as log:
    table = pd.concat([pd.read_csv(path) for path in snakemake.input.cases], ignore_index=True)
    write_csv(snakemake.output.table, table)
    write_csv(snakemake.output.verdicts,
              verdict_frame("magnification", magnification_verdicts(table)))
    log.write(table.to_string() + "\n")
