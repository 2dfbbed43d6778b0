"""Stage report: the self-contained HTML page (see mcng.report)."""

from pathlib import Path

from mcng.intermediates import DIMENSION, load_intermediate
from mcng.io import write_text
from mcng.report import ReportInputs, render_report
from mcng.scenario import load_scenario
from mcng.stagelog import stage_log

inputs = snakemake.input
tables = {Path(path).stem: Path(path) for path in inputs.tables}
figures = {Path(path).stem: Path(path) for path in inputs.figures}
figures["correlation_sum"] = Path(inputs.correlation_sum)
animations = {Path(path).stem.removeprefix("trial_"): Path(path) for path in inputs.animations}
for path in map(Path, inputs.sweep):
    (tables if path.suffix == ".csv" else figures)["sweep"] = path
with stage_log(snakemake.log[0]) as log:
    dimensions = [load_intermediate(path, DIMENSION) for path in inputs.dimensions]
    page = render_report(ReportInputs(
        tables=tables, figures=figures, dimensions=dimensions,
        seeds=list(snakemake.params.config["seeds"]), figure_seed=snakemake.params.seed,
        config=snakemake.params.config, benchmarks=Path(snakemake.params.benchmarks),
        animations=animations,
        repository=Path(snakemake.scriptdir).parent.parent,
        scenario_description=load_scenario(inputs.scenario).description,
    ))
    write_text(snakemake.output[0], page)
    log.write(f"wrote {snakemake.output[0]} ({len(page) / 1e6:.2f} MB)\n")
