"""Stage animation: Figure 3, alive -- one net's GIF of the first seed's nominal trials."""

from mcng.experiment.behaviour import free_space_assemblies
from mcng.experiment.net_names import net_label
from mcng.pipeline.intermediates import GAS, load_intermediate, load_trials
from mcng.pipeline.stagelog import stage_log
from mcng.report.figures.animation import animate_trials
from mcng.world.scenario import load_scenario

params = snakemake.params
net = snakemake.wildcards.net
azimuths = [field["azimuth_deg"] for field in params.fields]
widths = [field["width_deg"] for field in params.fields]
with stage_log(snakemake.log[0]) as log:
    scenario = load_scenario(snakemake.input.scenario)
    trials = load_trials(snakemake.input.trials)
    nominal = trials[trials["start"] == 0]
    # The right start first: the paper's account of mcNG2 is about it.
    by_side = {side: nominal[nominal["side"] == side].reset_index(drop=True)
               for side in ("right", "left") if side in set(nominal["side"])}
    prototypes = load_intermediate(snakemake.input.gas, GAS)["prototypes"]
    frames = animate_trials(
        snakemake.output[0], by_side, scenario, prototypes,
        free_space_assemblies(prototypes, azimuths, params.behaviour["free_space_front_max"]),
        azimuths, widths, title=f"{net_label(net)}, seed {params.seed}",
        body_radius=params.body_diameter / 2.0)
    log.write(f"{net}: {frames} frames -> {snakemake.output[0]}\n")
