# mcng: Villmann & Heinze's magnification-controlled Neural Gas, replicated end to end.
#   snakemake -j2                                   # paper-scale default config
#   snakemake -j2 --configfile config/small.yaml    # the small config (tests, CI)
# The stages live in workflow/rules/, one file each; common.smk validates the config.

configfile: "config/config.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/collect.smk"
include: "workflow/rules/dimension.smk"
include: "workflow/rules/gas.smk"
include: "workflow/rules/sensorimotor.smk"
include: "workflow/rules/trials.smk"
include: "workflow/rules/situations.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/sensitivity.smk"
include: "workflow/rules/summary.smk"


rule all:
    input:
        "reports/report.html",
        "reports/summary.md",
    default_target: True
