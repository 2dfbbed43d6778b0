# The contrast over the planner: does a controlled map collide less than NG, and over which of
# the planner's settings? (issue 32, docs/method.md, *The contrast over the planner*)
#   snakemake -j2 --configfile config/contrast.yaml
#   snakemake --profile profiles/slurm --configfile config/contrast.yaml
# An overlay of config/config.yaml (config/small.yaml first for the quick run the tests use).
# The grid is the product of its two axes, each one config key with its values: one variant
# per combination, named from its values (depth3_collision-5), checked like any variant, with
# its results under data/sensitivity/<variant>/. The first axis is the contrast figure's x,
# the second its lines. A depth variant runs only its trials (and its behaviour table); a
# penalty's variants replay the default's recorded online steps under their own reward, once
# for all depths (mcng.pipeline.sensitivity.result_owners), and run their trials; the variant
# at the default's depth and penalty is the default run itself. The report gains a section with
# the seed-paired differences mcNG1 - NG and mcNG2 - NG per start, the figure, and the range
# of depths at which each is below zero with its interval excluding zero
# (reports/tables/contrast.csv, contrast_summary.csv).
sensitivity:
  grid:
    # The anticipation depth of the trials (1 = the paper's one-step footnote rule).
    depth:
      sensorimotor.depth: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]
    # The evaluation signal's value of a collision (default -1).
    collision:
      reward.collision: [-1.0, -5.0]
