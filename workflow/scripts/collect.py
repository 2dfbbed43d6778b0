"""Stage collect: the random walk of one seed (see mcng.world.collect)."""

from mcng.common.io import save_npz
from mcng.common.progress import Progress
from mcng.common.seeding import stream_int
from mcng.pipeline.stagelog import stage_log
from mcng.world.collect import collect_random_walk

seed = int(snakemake.wildcards.seed)
n_transitions = snakemake.params.settings["transitions"]
with stage_log(snakemake.log[0]) as log:
    progress = Progress(n_transitions, f"collect seed {seed}", stream=log)
    walk = collect_random_walk(n_transitions, seed=stream_int(seed, "collect"),
                               scenario=snakemake.input.scenario, progress=progress,
                               respawn_after=snakemake.params.settings["respawn_after"],
                               **snakemake.params.world)
    save_npz(snakemake.output[0], walk)
    log.write(f"wrote {snakemake.output[0]}: {n_transitions} transitions, "
              f"{int(walk['collisions'].sum())} collisions\n")
