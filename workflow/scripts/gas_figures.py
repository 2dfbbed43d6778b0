"""Stage gas_figures: Figure 2 (the prototypes of each net) and the entropy traces, one seed."""

from functools import partial

from mcng.common.io import save_figure
from mcng.pipeline.intermediates import GAS, load_intermediate
from mcng.pipeline.stagelog import stage_log
from mcng.report.figures.gas import figure_entropy_traces, figure_prototypes
from mcng.report.figures.world import draw_scenario
from mcng.world.scenario import load_scenario

fields = snakemake.params.fields
with stage_log(snakemake.log[0]) as log:
    gases = {net: load_intermediate(path, GAS)
             for net, path in zip(snakemake.params.nets, snakemake.input.gases, strict=True)}
    scenario = load_scenario(snakemake.input.scenario)
    figure = figure_prototypes(
        {net: gas["prototypes"] for net, gas in gases.items()},
        [field["azimuth_deg"] for field in fields], [field["width_deg"] for field in fields],
        scenario_axes_fn=partial(draw_scenario, scenario=scenario))
    save_figure(snakemake.output.prototypes, figure)
    n_units = max(int(gas["n_units"]) for gas in gases.values())
    save_figure(snakemake.output.entropy,
                figure_entropy_traces({net: gas["entropy_trace"] for net, gas in gases.items()},
                                      n_units))
    log.write(f"Figure 2 from seed {snakemake.params.seed}\n")
