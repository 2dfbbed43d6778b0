"""Stage learning_curves_table: every seed's learning curves over seeds, and the claim that
learning while acting reaches the closed-set net's collision rate in fewer environment steps
(mcng.experiment.learning_curves)."""

import pandas as pd

from mcng.common.io import write_csv
from mcng.experiment.learning_curves import (
    learning_curves_table,
    steps_to_reach_table,
    steps_verdicts,
)
from mcng.experiment.verdicts import verdict_frame
from mcng.pipeline.stagelog import stage_log

params = snakemake.params
with stage_log(snakemake.log[0]) as log:
    per_seed = pd.concat([pd.read_csv(path) for path in snakemake.input.curves],
                         ignore_index=True)
    table = learning_curves_table(per_seed, params.closed, params.closed_set_end)
    steps = steps_to_reach_table(per_seed, params.closed)
    verdicts = verdict_frame("learning_curves", steps_verdicts(steps))
    write_csv(snakemake.output.table, table)
    write_csv(snakemake.output.steps, steps)
    write_csv(snakemake.output.verdicts, verdicts)
    log.write(steps.to_string() + "\n" + verdicts[["id", "observed", "verdict"]].to_string()
              + "\n")
