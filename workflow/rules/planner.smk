# The planner's anticipation depth by a rule on the scene alone, fixed before any net is judged
# (mcng.experiment.planner_criterion): a perfect-model planner's trials from every seed's
# starts. It reads no net, so no training reruns it.


rule planner_criterion:
    input:
        scenario=config["scenario"],
        code=code("planner_criterion"),
    output:
        table="reports/tables/planner_criterion.csv",
    log:
        "logs/planner_criterion.log",
    benchmark:
        "logs/benchmarks/planner_criterion.tsv"
    resources:
        mem_mb=500,
        runtime=30,
    params:
        **stage_params(config, "planner_criterion"),
    script:
        "../scripts/planner_criterion.py"
