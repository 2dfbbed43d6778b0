# The three clusterers: a Neural Gas and two magnification-controlled ones.


rule train_gas:
    input:
        walk=RANDOM_WALK,
        dimension=dimension_input,
        code=code("train_gas"),
    output:
        GAS,
    params:
        **with_job(stage_param_functions("train_gas", part_of=lambda wildcards: wildcards.net)),
    log:
        "logs/train_gas/seed{seed}/{net}.log",
    benchmark:
        "logs/benchmarks/train_gas/seed{seed}/{net}.tsv"
    resources:
        mem_mb=1000,
        runtime=30,
    shell:
        stage_command("train_gas")
