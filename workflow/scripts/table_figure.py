"""Stage table_figure: one figure of the section list drawn from the tables it names."""

import importlib

import pandas as pd

from mcng.common.io import save_figure
from mcng.pipeline.stagelog import stage_log

with stage_log(snakemake.log[0]) as log:
    module, _, function = snakemake.params.draw.partition(":")
    draw = getattr(importlib.import_module(module), function)
    tables = [pd.read_csv(path) for path in snakemake.input.tables]
    save_figure(snakemake.output[0], draw(*tables))
    log.write(f"{snakemake.params.draw}({', '.join(snakemake.input.tables)}) -> "
              f"{snakemake.output[0]}\n")
