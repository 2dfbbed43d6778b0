# Behaviour: trials from the left and the right start, and from jittered starts.
# One job per seed runs every net's trials: the nets of a seed share their start poses and
# noise seeds (a paired design), and a job's start-up would otherwise cost more than a net's
# trials.


rule trials:
    input:
        gases=expand(GAS, net=GAS_NETS, allow_missing=True),
        sensorimotor=expand(SENSORIMOTOR, net=NETS, allow_missing=True),
        scenario=config["scenario"],
        code=code("trials"),
    output:
        trials=expand(TRIALS, net=NETS, allow_missing=True),
    log:
        "logs/trials/seed{seed}.log",
    benchmark:
        "logs/benchmarks/trials/seed{seed}.tsv"
    resources:
        mem_mb=1000,
        runtime=30,
    params:
        **stage_params(config, "trials"),
    script:
        "../scripts/trials.py"
