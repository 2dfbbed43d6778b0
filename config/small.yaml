# The small configuration, for tests and CI: the whole pipeline on little data (a minute or two).
# It is an overlay: `snakemake --configfile config/small.yaml` merges these keys onto
# config/config.yaml, so everything not named here keeps its paper-scale value.
seeds: [0, 1]

collect:
  transitions: 3000

dimension:
  max_points: 2000

nets:
  ng:             {n_units: 30, steps: 20000, control: none}
  mcng1:          {n_units: 30, steps: 20000, control: literal}
  mcng2:          {n_units: 30, steps: 40000, control: literal}
  mcng1_smoothed: {n_units: 30, steps: 20000, control: smoothed, lambda_final: 1.0}
  mcng2_smoothed: {n_units: 30, steps: 40000, control: smoothed, lambda_final: 1.0}
  perfect:        {map: perfect, turns: [-4, -1, 0, 1, 4], edges_steps: [1, 5]}

sensorimotor:
  online_steps: 600

trials:
  max_steps: 80
  jitter:
    per_side: 3

learning_curve:
  steps: [500, 1500]

magnification:
  replicates: 1
  lambda_finals: [1.0]
  cases:
    - {dim: 1, m: 0.0, n_units: 30, steps: 200000}
    - {dim: 1, m: 2.0, n_units: 30, steps: 200000}
