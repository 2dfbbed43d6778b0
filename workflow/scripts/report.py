"""Stage report: the self-contained HTML page (see mcng.report.page and mcng.report.sections)."""

from pathlib import Path

from mcng.common.io import write_text
from mcng.pipeline.intermediates import DIMENSION, load_intermediate
from mcng.pipeline.stagelog import stage_log
from mcng.report.page import ReportInputs, render_report
from mcng.world.scenario import load_scenario

inputs = snakemake.input
with stage_log(snakemake.log[0]) as log:
    # The tables, figures and animations are the section list's files (the rule's inputs
    # come from the same list), read from the working directory.
    page = render_report(ReportInputs(
        config=snakemake.params.config,
        dimensions=[load_intermediate(path, DIMENSION) for path in inputs.dimensions],
        benchmarks=Path(snakemake.params.benchmarks),
        repository=Path(snakemake.scriptdir).parent.parent,
        scenario_description=load_scenario(inputs.scenario).description,
    ))
    write_text(snakemake.output[0], page)
    log.write(f"wrote {snakemake.output[0]} ({len(page) / 1e6:.2f} MB)\n")
