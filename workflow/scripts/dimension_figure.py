"""Stage dimension_figure: one seed's correlation sum and local slopes, with the fit range."""

from mcng.common.io import save_figure
from mcng.learning.dimension import CorrelationDimension
from mcng.pipeline.intermediates import DIMENSION, load_intermediate
from mcng.pipeline.stagelog import stage_log
from mcng.report.figures.dimension import figure_correlation_sum

seed = int(snakemake.wildcards.seed)
with stage_log(snakemake.log[0]):
    result = CorrelationDimension.from_dict(load_intermediate(snakemake.input[0], DIMENSION))
    save_figure(snakemake.output[0],
                figure_correlation_sum(result, title=f"Sensory vectors, seed {seed}"))
