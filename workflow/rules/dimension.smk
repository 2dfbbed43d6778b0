# The Grassberger-Procaccia dimension of what the robot saw fixes the control exponent.


rule dimension:
    input:
        walk=RANDOM_WALK,
        code=code("dimension"),
    output:
        result=DIMENSION,
    log:
        "logs/dimension/seed{seed}.log",
    benchmark:
        "logs/benchmarks/dimension/seed{seed}.tsv"
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        **stage_params(config, "dimension"),
    script:
        "../scripts/dimension.py"


# A figure apart from the estimate: plotting costs a job more than the estimate, and the report
# shows the first seed's (`snakemake reports/figures/seed3/correlation_sum.png` draws another).
rule dimension_figure:
    input:
        DIMENSION,
        code=code("dimension_figure"),
    output:
        "reports/figures/seed{seed}/correlation_sum.png",
    log:
        "logs/dimension_figure/seed{seed}.log",
    benchmark:
        "logs/benchmarks/dimension_figure/seed{seed}.tsv"
    script:
        "../scripts/dimension_figure.py"
