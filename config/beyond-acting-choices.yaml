# The acting nets' two free choices varied, on top of config/beyond.yaml (run after its result
# was seen, so a check of that result's robustness, not a test fixed in advance):
#   snakemake -j2 --configfile config/beyond.yaml config/beyond-acting-choices.yaml
# Beside ng_acting (eta_min 0.05, schedules over 10 000 views) it adds the same net with weights
# that hardly forget (eta_min 0.001: about exact averages over the life) and with schedules that
# end five times sooner (2 000 views). Each is tried on the learning curve and gets its claim
# against NG, in the family beyond the paper (so the family's adjustment differs from
# beyond.yaml's alone). No closed-set stage reruns: the acting nets have stages of their own.
nets:
  ng_acting_exact: {n_units: 30, steps: 10000, control: none, learning: acting, closed: ng,
                    eta_min: 0.001}
  ng_acting_fast:  {n_units: 30, steps: 2000, control: none, learning: acting, closed: ng,
                    eta_min: 0.05}
