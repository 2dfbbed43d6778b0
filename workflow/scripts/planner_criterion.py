"""Stage planner_criterion: the smallest anticipation depth at which a planner with the
simulator as its model passes every trial that can be passed (mcng.experiment.planner_criterion),
per depth and start side."""

from mcng.common.io import write_columns_csv
from mcng.experiment.planner_criterion import criterion_columns, planner_criterion
from mcng.pipeline.stagelog import stage_log
from mcng.world.scenario import load_scenario

params = snakemake.params
with stage_log(snakemake.log[0]) as log:
    result = planner_criterion(load_scenario(snakemake.input.scenario), params.robot,
                               params.reward, params.discount, params.trials, params.seeds)
    write_columns_csv(snakemake.output.table, criterion_columns(result))
    for row in result.rows:
        log.write(f"{row}\n")
    log.write(f"chosen depth: {result.depth}\n")
