# The map of the literal control rule's constants (docs/method.md, *The constants of
# eq. 4.9, mapped*): does eq. 4.9 as the paper writes it meet the theory's alpha(m+1) for some
# eps0 and eps_max, and is Table 1's match specific to ours (eps0 1, eps_max 0.9)?
#   snakemake -j2 --configfile config/constants.yaml
#   snakemake --profile profiles/slurm --configfile config/constants.yaml
# An overlay of config/config.yaml (config/small.yaml first for the quick run). The map is the
# product of its axes, each one gas key with its values: one variant per combination, named
# from its values (eps0_0.1_cap0.5_lf0.01: the axis eps0_ ends in _ to keep its value apart),
# its results under data/sensitivity/<variant>/. A
# variant trains the literal nets (mcng1, mcng2) and the plain net they are compared with, on
# the default's random walks and d_GP, makes their entropy and representation tables, and runs
# the theory check's cases under the literal rule at its own lambda_final; it runs no
# sensorimotor learning and no trials (nothing the map shows reads them). The point at the
# default's constants is the default run itself (no variant), and the theory check of two variants that
# differ only in lambda_final is run once (mcng.pipeline.sensitivity.result_owners). The report
# gains a section with the map's table, its figure and sentences generated from them
# (reports/tables/constants_theory.csv, constants_robot.csv, constants_trace.csv,
# constants_summary.csv).
sensitivity:
  constants:
    # eps_0(t) = eps0 * eps(t) / B0^m: two decades around the calibrated 1.
    eps0_:
      gas.eps0: [0.1, 1.0, 10.0]
    # The cap on the local rate; null is no cap, eq. 4.9 as written.
    cap:
      gas.eps_max: [0.5, 0.9, null]
    # The end of the neighbourhood schedule, both ends the theory check measures.
    lf:
      gas.lambda_final: [0.01, 1.0]
