"""Stage sensitivity_table: every claim's verdict in the default and in each variant, and per
claim whether it is robust or which choices flip it (mcng.pipeline.sensitivity)."""

import pandas as pd

from mcng.common.io import write_csv
from mcng.pipeline.sensitivity import DEFAULT, axis_variants, sensitivity_summary, sensitivity_table
from mcng.pipeline.stagelog import stage_log

with stage_log(snakemake.log[0]) as log:
    # Only the axes, names and overlays are needed here, not the variants' merged configs.
    run_variants = axis_variants({"sensitivity": snakemake.params.sensitivity})
    paths = [snakemake.input.default, *snakemake.input.variants]
    names = [DEFAULT] + [variant.name for variant in run_variants]
    claims = {name: pd.read_csv(path, keep_default_na=False, na_values=[""])
              for name, path in zip(names, paths, strict=True)}
    table = sensitivity_table(claims, run_variants)
    summary = sensitivity_summary(table)
    write_csv(snakemake.output.table, table)
    write_csv(snakemake.output.summary, summary)
    log.write(summary[["id", "summary"]].to_string() + "\n")
