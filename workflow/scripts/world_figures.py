"""Stage world_figures: the scenario from above and the camera pipeline at the right start."""

from mcng.common.io import save_figure
from mcng.pipeline.stagelog import stage_log
from mcng.report.figures.world import figure_camera_pipeline, figure_scenario
from mcng.world.scenario import load_scenario

with stage_log(snakemake.log[0]) as log:
    scenario = load_scenario(snakemake.input.scenario)
    save_figure(snakemake.output.scenario, figure_scenario(scenario))
    # The right start faces an obstacle: the pipeline figure shows the front fields respond.
    pose = scenario.starts["right"]
    save_figure(snakemake.output.camera,
                figure_camera_pipeline(pose, scenario, snakemake.params.camera,
                                       seed=snakemake.params.seed))
    log.write(f"camera pipeline at the right start {pose}\n")
