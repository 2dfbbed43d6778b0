"""Stage constants_table: the map of the literal rule's constants (mcng.experiment.constants)."""

import itertools

import pandas as pd

from mcng.common.io import write_csv
from mcng.experiment.constants import (
    constants_robot,
    constants_summary,
    constants_theory,
    constants_trace,
    point_settings,
)
from mcng.pipeline.intermediates import GAS, load_intermediate
from mcng.pipeline.stagelog import stage_log

params, inputs = snakemake.params, snakemake.input
with stage_log(snakemake.log[0]) as log:
    points = {point: point_settings(gas) for point, gas in params.points.items()}
    names = list(points)
    gases = iter(inputs.gases)
    records = {point: [{"seed": seed, "net": net, **load_intermediate(next(gases), GAS)}
                       for seed, net in itertools.product(params.seeds,
                                                          params.literal_nets[point])]
               for point in names}
    theory = constants_theory(points, dict(zip(names, map(pd.read_csv, inputs.cases),
                                               strict=True)))
    robot = constants_robot(
        points, dict(zip(names, map(pd.read_csv, inputs.entropy), strict=True)),
        dict(zip(names, map(pd.read_csv, inputs.representation), strict=True)))
    trace = constants_trace(points, records)
    summary = constants_summary(theory, robot, trace)
    write_csv(snakemake.output.theory, theory)
    write_csv(snakemake.output.robot, robot)
    write_csv(snakemake.output.trace, trace)
    write_csv(snakemake.output.summary, summary)
    log.write(theory.to_string() + "\n" + robot.to_string() + "\n"
              + "\n".join(summary["answer"]) + "\n")
