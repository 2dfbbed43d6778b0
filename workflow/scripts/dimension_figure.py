"""Stage dimension_figure: one seed's correlation sum and local slopes, with the fit range."""

from mcng.dimension import CorrelationDimension
from mcng.figures.dimension import figure_correlation_sum
from mcng.intermediates import DIMENSION, load_intermediate
from mcng.io import save_figure
from mcng.stagelog import stage_log

seed = int(snakemake.wildcards.seed)
with stage_log(snakemake.log[0]):
    result = CorrelationDimension.from_dict(load_intermediate(snakemake.input[0], DIMENSION))
    save_figure(snakemake.output[0],
                figure_correlation_sum(result, title=f"Sensory vectors, seed {seed}"))
