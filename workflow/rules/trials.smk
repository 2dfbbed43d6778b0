# Behaviour: trials from the left and the right start, and from jittered starts.


rule trials:
    input:
        gas=GAS,
        sensorimotor=SENSORIMOTOR,
        scenario=config["scenario"],
        code=code("trials"),
    output:
        TRIALS,
    params:
        world=world_params(),
        settings=config["trials"],
        depth=config["sensorimotor"]["depth"],
    log:
        "logs/trials/seed{seed}/{net}.log",
    benchmark:
        "logs/benchmarks/trials/seed{seed}/{net}.tsv"
    resources:
        mem_mb=1000,
        runtime=30,
    script:
        "../scripts/trials.py"
