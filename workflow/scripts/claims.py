"""Stage claims: every stage's verdicts in one table, reports/tables/claims.csv."""

import pandas as pd

from mcng.common.io import write_csv
from mcng.experiment.verdicts import merge_verdicts
from mcng.pipeline.stagelog import stage_log

with stage_log(snakemake.log[0]) as log:
    claims = merge_verdicts([pd.read_csv(path, keep_default_na=False, na_values=[""])
                             for path in snakemake.input.sources])
    write_csv(snakemake.output[0], claims)
    log.write(claims[["source", "id", "verdict"]].to_string() + "\n")
