# The Grassberger-Procaccia dimension of what the robot saw fixes the control exponent.


rule dimension:
    input:
        walk=RANDOM_WALK,
        code=code("dimension"),
    output:
        result=DIMENSION,
        figure="reports/figures/seed{seed}/correlation_sum.png",
    params:
        settings=config["dimension"],
    log:
        "logs/dimension/seed{seed}.log",
    benchmark:
        "logs/benchmarks/dimension/seed{seed}.tsv"
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/dimension.py"
