# Enough seeds for the behavioural claims the default run leaves "not decidable":
#
#   snakemake --profile profiles/slurm --configfile config/power.yaml    # on a cluster
#   snakemake -j2 --configfile config/power.yaml                         # locally: ~11 x the default
#
# How the number was derived (docs/method.md, *Statistics*): for each claim judged "not
# decidable", claims.csv gives `seeds_needed`, the seeds at which the observed effect would be
# detected with 80 % power by a one-sided test at Bonferroni's level over the behavioural family
# (2.5 % / 20; the t-test's power as an approximation of the sign-flip test's, with the
# observed per-seed spread). The count is the largest seeds_needed over the undecided claims
# whose observed effect is at least the smallest effect that matters (a comparison's margin; for
# a rate claim the default margin 0.1 from its threshold), as printed by
#
#   python -m mcng.experiment.power reports/tables/claims.csv data/paper/behaviour_claims.yaml
#
# on the default run (planner depth 9):
#
#   mcng2_fewer_collisions                   111  (effect -0.121)
#   mcng1_less_curved                         98  (-0.142)
#   mcng1_fewer_collisions                    90  (-0.145)
#   controlled_less_curved                    85,  controlled_fewer_collisions 83,
#   mcng2_less_curved                         80,  mcng2_codes_the_wall_as_free_space_right 55,
#   mcng1_collides_less_than_ng_right         33
#
# Left out, with an observed effect below the smallest that matters: ng_passes_left (0.47
# against 0.5: 1632 seeds), mcng1_passes_left (0.40: 176), mcng2_turns_rarely (-0.07: 147); and
# those whose effect lies on the wrong side (no number of seeds helps). When the default run's
# results change, rerun the command and update this file.
#
# The seeds are independent replications like the default's ten (which they include, so those
# ten seeds' files are reused). Every per-seed job is the default's; the stages that read every
# seed (entropy_table, behaviour_table, sensory_statistics, the report) grow about elevenfold,
# which stays within the SLURM profile's runtime and memory as sized at ten seeds
# (profiles/slurm/config.yaml); check their logs' last lines after a first run.
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23,
        24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40, 41, 42, 43, 44, 45,
        46, 47, 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60, 61, 62, 63, 64, 65, 66, 67,
        68, 69, 70, 71, 72, 73, 74, 75, 76, 77, 78, 79, 80, 81, 82, 83, 84, 85, 86, 87, 88, 89,
        90, 91, 92, 93, 94, 95, 96, 97, 98, 99, 100, 101, 102, 103, 104, 105, 106, 107, 108,
        109, 110]
