# The neuron-count sweep: does mcNG2 collide because it has "too few neurons" (paper, 5.2)?
#   snakemake -j2 --configfile config/sweep-neurons.yaml
# An overlay of config/config.yaml: every net is also trained with each of these numbers of
# neurons (as ng_n10, mcng2_n80, ...), through its sensorimotor stage and trials, and the report
# gains a section with entropy and collision rate against the number of neurons.
sweep:
  n_units: [10, 20, 30, 50, 80]
