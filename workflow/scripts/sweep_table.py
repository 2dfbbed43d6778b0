"""Stage sweep_table: entropy and collision rate against the number of neurons, and the
verdict on the paper's "too few neurons"."""

import pandas as pd

from mcng.common.io import write_csv
from mcng.experiment.sweep import sweep_table, sweep_verdict
from mcng.experiment.verdicts import verdict_frame
from mcng.pipeline.stagelog import stage_log

with stage_log(snakemake.log[0]) as log:
    metrics = pd.read_csv(snakemake.input.metrics)
    table = sweep_table(pd.read_csv(snakemake.input.by_seed), metrics,
                        snakemake.params.base_nets)
    verdict = verdict_frame("sweep", [sweep_verdict(table, metrics)])
    write_csv(snakemake.output.table, table)
    write_csv(snakemake.output.verdicts, verdict)
    log.write(table.to_string() + "\n" + verdict["observed"].iloc[0] + "\n")
