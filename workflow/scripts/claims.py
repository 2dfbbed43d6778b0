"""Stage claims: every stage's verdicts in one table, reports/tables/claims.csv."""

import pandas as pd

from mcng.common.io import write_csv
from mcng.experiment import learning_curves, situations
from mcng.experiment.verdicts import merge_verdicts
from mcng.pipeline.stagelog import stage_log

# The sources whose claims share a family with another source's (beyond the paper), by the
# rule each judges a verdict with at the family's Holm-adjusted p-value.
JUDGES = {"representation": situations.judged_at, "learning_curves": learning_curves.judged_at}

with stage_log(snakemake.log[0]) as log:
    claims = merge_verdicts([pd.read_csv(path, keep_default_na=False, na_values=[""])
                             for path in snakemake.input.sources], JUDGES)
    write_csv(snakemake.output[0], claims)
    log.write(claims[["source", "id", "verdict"]].to_string() + "\n")
