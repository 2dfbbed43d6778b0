# Beyond the paper: its second open problem (section 6), "a clustering according to the utility
# of the action in addition to the input data". An overlay of the default run:
#   snakemake -j2 --configfile config/beyond.yaml                     (paper scale)
#   snakemake -j1 --configfile config/small.yaml config/beyond.yaml   (the small run)
# It adds one net and changes none: the paper's nets, claims and verdicts stay the default's
# (the utility net's claim is in the family beyond the paper), and the report gains "Beyond the paper".
#
# The utility net (control: utility; mcng.learning.utility, docs/method.md "Clustering by
# utility") is a Neural Gas trained on the same random walk as the paper's nets, for mcNG1's
# steps, from the stream of its size (the same initial prototypes and inputs as NG): each
# frame's local learning rate is eps(t) * u, u = 1 + utility_gain * utility_discount^k (k the
# steps to the walk's next collision), normalised to mean 1 over the walk. utility_discount
# is the planner's (sensorimotor.discount); utility_gain 4 gives a colliding frame five times
# the weight of one far from any collision.
nets:
  utility: {n_units: 30, steps: 117210, control: utility, utility_gain: 4.0,
            utility_discount: 0.9}
