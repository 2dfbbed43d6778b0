# Enough seeds for the behavioural claims the default run leaves "not decidable":
#
#   snakemake --profile profiles/slurm --configfile config/power.yaml    # on a cluster
#   snakemake -j2 --configfile config/power.yaml                         # locally: ~9 x the default
#
# How the number was derived (docs/method.md, *Statistics*): for each claim judged "not
# decidable", claims.csv gives `seeds_needed`, the seeds at which the observed effect would be
# detected with 80 % power by a one-sided test at Bonferroni's level over the behavioural family
# (2.5 % / 20; the t-test's power as an approximation of the sign-flip test's, with the
# observed per-seed spread). The count here is
# mcng.experiment.power.seeds_for_power(claims, behaviour claims): the largest seeds_needed over
# the undecided claims whose observed effect is at least their margin (the smallest effect that
# matters), from the default run's trials (the default config's trial_metrics.csv, judged with
# this rule):
#
#   mcng2_codes_the_wall_as_free_space_right  89  (Cliff's delta 0.14, margin 0.1)
#   mcng2_avoids_later_than_mcng1_right       61  (0.24)
#   mcng1_fewer_collisions                    53  (-0.10)
#   mcng1_less_curved                         41  (-0.14)
#   controlled_less_curved                    28,  mcng2_less_curved 27,
#   mcng1_collides_less_than_ng_right         13,  mcng1_avoids_right 10
#
# Left out, with an observed effect below their margin: mcng2_turns_rarely (-0.07: 61 seeds),
# controlled_fewer_collisions (-0.05: 163), mcng2_fewer_collisions (-0.002: 91 442); and
# ng_collides_right, whose observed rate (0.45) lies on the wrong side of 0.5. When the default
# run's results change, recompute the count from its claims.csv and update this file.
#
# The seeds are independent replications like the default's ten (which they include, so those
# ten seeds' files are reused). Every per-seed job is the default's; the stages that read every
# seed (entropy_table, behaviour_table, sensory_statistics, the report) grow about ninefold,
# which stays within the SLURM profile's runtime and memory as sized at ten seeds
# (profiles/slurm/config.yaml); check their logs' last lines after a first run.
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24,
        25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40, 41, 42, 43, 44, 45,
        46, 47, 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60, 61, 62, 63, 64, 65, 66,
        67, 68, 69, 70, 71, 72, 73, 74, 75, 76, 77, 78, 79, 80, 81, 82, 83, 84, 85, 86, 87,
        88]
