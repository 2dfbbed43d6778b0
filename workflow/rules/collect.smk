# The world: a Khepera driven by random motor commands records what its camera sees.


rule collect:
    input:
        scenario=config["scenario"],
        code=code("collect"),
    output:
        RANDOM_WALK,
    log:
        "logs/collect/seed{seed}.log",
    benchmark:
        "logs/benchmarks/collect/seed{seed}.tsv"
    resources:
        mem_mb=1000,
        runtime=30,
    params:
        **stage_params(config, "collect"),
    script:
        "../scripts/collect.py"


rule world_figures:
    input:
        scenario=config["scenario"],
        code=code("world_figures"),
    output:
        scenario="reports/figures/scenario.png",
        camera="reports/figures/camera_pipeline.png",
    log:
        "logs/world_figures.log",
    benchmark:
        "logs/benchmarks/world_figures.tsv"
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        camera=config["camera"],
        seed=FIGURE_SEED,
    script:
        "../scripts/world_figures.py"
