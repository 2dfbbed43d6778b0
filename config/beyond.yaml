# Beyond the paper: its two open problems (section 6), "a simultaneous learning of the structure
# of the sensory space along with the training of the competence and evaluation weights" and "a
# clustering according to the utility of the action in addition to the input data". An overlay
# of the default run:
#   snakemake -j2 --configfile config/beyond.yaml                     (paper scale)
#   snakemake -j1 --configfile config/small.yaml config/beyond.yaml   (the small run)
# It adds three nets and changes none: the paper's nets, claims and verdicts stay the default's
# (the claims beyond the paper are a family of their own), and the report gains "Beyond the paper".
#
# The utility net (control: utility; mcng.learning.utility, docs/method.md "Clustering by
# utility") is a Neural Gas trained on the same random walk as the paper's nets, for mcNG1's
# steps, from the stream of its size (the same initial prototypes and inputs as NG): each
# frame's local learning rate is eps(t) * u, u = 1 + utility_gain * utility_discount^k (k the
# steps to the walk's next collision), normalised to mean 1 over the walk. utility_discount
# is the planner's (sensorimotor.discount); utility_gain 4 gives a colliding frame five times
# the weight of one far from any collision.
#
# The acting nets (learning: acting; mcng.learning.acting, docs/method.md "Learning while
# acting") read no closed set: each view the robot sees is learned once, as it is seen, and its
# winner is the situation the weights learn from in the same step, for the closed-set nets'
# whole life (collect.transitions + sensorimotor.online_steps steps). Their schedules decay
# over `steps` views and then hold; the weights forget at eta_min per visit, as the units move;
# the controlled one estimates d_GP (and eq. 4.9's scale) on its first calibration_steps views
# (by default dimension.max_points, as many as the closed set's d_GP is estimated from). `closed` is the closed-set net each is compared with on the
# learning curve (learning_curve: in config.yaml), in the claim "learning while acting reaches
# the closed-set net's collision rate in fewer environment steps".
nets:
  ng_acting:    {n_units: 30, steps: 10000, control: none, learning: acting, closed: ng,
                 eta_min: 0.05}
  mcng1_acting: {n_units: 30, steps: 10000, control: literal, learning: acting, closed: mcng1,
                 eta_min: 0.05}
  utility: {n_units: 30, steps: 117210, control: utility, utility_gain: 4.0,
            utility_discount: 0.9}

# The learning curve: the paper's closed-set nets and the perfect map (config.yaml's list) and
# the utility net, a closed-set net too, beside every acting net.
learning_curve:
  nets: [ng, mcng1, mcng2, perfect, utility]
