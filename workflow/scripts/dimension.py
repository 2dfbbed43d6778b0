"""Stage dimension: the Grassberger-Procaccia dimension of one seed's sensory vectors."""

import sys
import warnings

from mcng.common.io import write_json
from mcng.common.seeding import stream_int
from mcng.learning.dimension import UnreliableDimensionWarning, correlation_dimension
from mcng.pipeline.intermediates import RANDOM_WALK, load_intermediate
from mcng.pipeline.stagelog import stage_log

seed = int(snakemake.wildcards.seed)
settings = snakemake.params.settings
with stage_log(snakemake.log[0]) as log:
    observations = load_intermediate(snakemake.input.walk, RANDOM_WALK)["observations"]
    # Data that cannot support the estimate are named in the log as on the terminal: every
    # controlled net's m = 2 / d_GP rests on it.
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", UnreliableDimensionWarning)
        result = correlation_dimension(observations, max_points=settings["max_points"],
                                       n_radii=settings["n_radii"],
                                       theiler_window=settings["theiler_window"],
                                       random_state=stream_int(seed, "dimension"))
    for warning in caught:
        line = f"warning: {snakemake.input.walk}: {warning.message}\n"
        log.write(line)
        sys.stderr.write(line)
    write_json(snakemake.output.result, result.to_dict())
    log.write(f"d_GP = {result.dimension:.4f} from {result.n_points} points, "
              f"fit range {result.fit_range}\n")
