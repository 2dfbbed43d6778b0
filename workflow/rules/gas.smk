# The clusterers: a Neural Gas and the magnification-controlled ones. One job per seed trains
# every net (each from the stream of its size, so each file is what a job of its own would
# write): a job's start-up would otherwise cost more than a net's training. Its params are
# each net's own settings, so an edit of the control's constants reruns the seed's gas job
# and what follows it, but no random walk or dimension.


rule train_gas:
    input:
        walk=RANDOM_WALK,
        dimension=dimension_input,
        code=code("train_gas"),
    output:
        expand(GAS, net=CLOSED_GAS_NETS, allow_missing=True),
    log:
        "logs/train_gas/seed{seed}.log",
    benchmark:
        "logs/benchmarks/train_gas/seed{seed}.tsv"
    resources:
        mem_mb=1000,
        runtime=30,
    params:
        **stage_params(config, "train_gas"),
    script:
        "../scripts/train_gas.py"
