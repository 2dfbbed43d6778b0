# The three clusterers: a Neural Gas and two magnification-controlled ones. One job per net:
# a net trains for long, and its params are its own settings only (a plain NG does not read
# the control's constants, so an edit of one does not rerun it).


rule train_gas:
    input:
        walk=RANDOM_WALK,
        dimension=dimension_input,
        code=code("train_gas"),
    output:
        GAS,
    log:
        "logs/train_gas/seed{seed}/{net}.log",
    benchmark:
        "logs/benchmarks/train_gas/seed{seed}/{net}.tsv"
    resources:
        mem_mb=1000,
        runtime=30,
    params:
        **stage_param_functions("train_gas", part_of=lambda wildcards: wildcards.net),
    script:
        "../scripts/train_gas.py"
