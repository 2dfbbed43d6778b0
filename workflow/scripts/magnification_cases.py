"""Stage magnification_cases: α' of every case of the theory check, under one rule and λ_f."""

from mcng.common.io import write_csv
from mcng.experiment.magnification import magnification_table
from mcng.pipeline.stagelog import stage_log

wildcards = snakemake.wildcards
with stage_log(snakemake.log[0]) as log:
    cases = [{**case, "control": wildcards.control,
              "lambda_final": float(wildcards.lambda_final)}
             for case in snakemake.params.cases]
    table = magnification_table(cases, random_state=range(snakemake.params.replicates),
                                **snakemake.params.gas)
    # Per-seed tuples do not fit a CSV cell; the mean and sd columns carry them.
    table = table.drop(columns=["seeds", "alpha_per_seed"])
    write_csv(snakemake.output[0], table)
    log.write(table.to_string() + "\n")
