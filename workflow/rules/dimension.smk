# The Grassberger-Procaccia dimension of what the robot saw fixes the control exponent.


rule dimension:
    input:
        walk=RANDOM_WALK,
        code=code("dimension"),
    output:
        result=DIMENSION,
    params:
        **with_job(stage_params(config, "dimension")),
    log:
        "logs/dimension/seed{seed}.log",
    benchmark:
        "logs/benchmarks/dimension/seed{seed}.tsv"
    resources:
        mem_mb=1000,
        runtime=10,
    shell:
        stage_command("dimension")


# A figure apart from the estimate: plotting costs a job more than the estimate, and the report
# shows the first seed's (`snakemake reports/figures/seed3/correlation_sum.png` draws another).
rule dimension_figure:
    input:
        DIMENSION,
        code=code("dimension_figure"),
    output:
        "reports/figures/seed{seed}/correlation_sum.png",
    params:
        **with_job(),
    log:
        "logs/dimension_figure/seed{seed}.log",
    benchmark:
        "logs/benchmarks/dimension_figure/seed{seed}.tsv"
    shell:
        stage_command("dimension_figure")
