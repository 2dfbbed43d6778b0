"""Stage behaviour_figures: Figure 3 for one seed (the collision statistics are the section
list's, drawn by the table_figure rule)."""

from mcng.common.io import save_figure
from mcng.pipeline.intermediates import load_trials
from mcng.pipeline.stagelog import stage_log
from mcng.report.figures.behaviour import figure_trials
from mcng.world.scenario import load_scenario

with stage_log(snakemake.log[0]) as log:
    trials_by_net = {}
    for net, path in zip(snakemake.params.nets, snakemake.input.trials, strict=True):
        trials = load_trials(path)
        # The paper's Figure 3: the nominal runs from the left and the right start (not the
        # safe starts' short trials).
        nominal = trials[(trials["start"] == 0) & trials["side"].isin(["left", "right"])]
        trials_by_net[net] = {side: frame.drop(columns=["side", "start"])
                              for side, frame in nominal.groupby("side", sort=False)}
    scenario = load_scenario(snakemake.input.scenario)
    save_figure(snakemake.output.trials, figure_trials(trials_by_net, scenario,
                                                      snakemake.params.body_diameter))
    log.write(f"Figure 3 from seed {snakemake.params.seed}\n")
