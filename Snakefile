# mcng: Villmann & Heinze's magnification-controlled Neural Gas, replicated end to end.
#   snakemake -j2                                   # paper-scale default config
#   snakemake -j2 --configfile config/small.yaml    # the small config (tests, CI)
# The stages live in workflow/rules/, one file each; common.smk validates the config and holds
# the paths and the functions the rules call.
import re


configfile: "config/config.yaml"


include: "workflow/rules/common.smk"


wildcard_constraints:
    seed=r"\d+",
    net="|".join(NETS),
    control="literal|smoothed",
    lambda_final=r"[0-9.e+-]+",
    # No variant without a sensitivity section: (?!) matches nothing.
    variant="|".join(map(re.escape, VARIANTS)) or "(?!)",


include: "workflow/rules/collect.smk"
include: "workflow/rules/dimension.smk"
include: "workflow/rules/gas.smk"
include: "workflow/rules/sensorimotor.smk"
include: "workflow/rules/acting.smk"
include: "workflow/rules/trials.smk"
include: "workflow/rules/planner.smk"
include: "workflow/rules/situations.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/sensitivity.smk"
include: "workflow/rules/summary.smk"


rule all:
    default_target: True
    input:
        "reports/report.html",
        "reports/summary.md",
