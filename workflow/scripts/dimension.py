"""Stage dimension: the Grassberger-Procaccia dimension of one seed's sensory vectors."""

from mcng.common.io import write_json
from mcng.common.seeding import stream_int
from mcng.learning.dimension import correlation_dimension
from mcng.pipeline.intermediates import RANDOM_WALK, load_intermediate
from mcng.pipeline.stagelog import stage_log

seed = int(snakemake.wildcards.seed)
settings = snakemake.params.settings
with stage_log(snakemake.log[0]) as log:
    observations = load_intermediate(snakemake.input.walk, RANDOM_WALK)["observations"]
    result = correlation_dimension(observations, max_points=settings["max_points"],
                                   n_radii=settings["n_radii"],
                                   theiler_window=settings["theiler_window"],
                                   random_state=stream_int(seed, "dimension"))
    write_json(snakemake.output.result, result.to_dict())
    log.write(f"d_GP = {result.dimension:.4f} from {result.n_points} points, "
              f"fit range {result.fit_range}\n")
