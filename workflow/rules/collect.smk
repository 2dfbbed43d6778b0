# The world: a Khepera driven by random motor commands records what its camera sees.


rule collect:
    input:
        scenario=config["scenario"],
        code=code("collect"),
    output:
        RANDOM_WALK,
    params:
        **with_job(stage_params(config, "collect")),
    log:
        "logs/collect/seed{seed}.log",
    benchmark:
        "logs/benchmarks/collect/seed{seed}.tsv"
    resources:
        mem_mb=1000,
        runtime=30,
    shell:
        stage_command("collect")


rule world_figures:
    input:
        scenario=config["scenario"],
        code=code("world_figures"),
    output:
        scenario="reports/figures/scenario.png",
        camera="reports/figures/camera_pipeline.png",
    params:
        **with_job(
            world=world_params(config),
            seed=FIGURE_SEED,
        ),
    log:
        "logs/world_figures.log",
    benchmark:
        "logs/benchmarks/world_figures.tsv"
    resources:
        mem_mb=1000,
        runtime=10,
    shell:
        stage_command("world_figures")
