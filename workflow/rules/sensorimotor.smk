# Competence and evaluation weights: the random transitions, then online steps in the simulator.


rule train_sensorimotor:
    input:
        walk=RANDOM_WALK,
        gas=GAS,
        scenario=config["scenario"],
        code=code("train_sensorimotor"),
    output:
        SENSORIMOTOR,
    params:
        **with_job(stage_params(config, "train_sensorimotor")),
    log:
        "logs/train_sensorimotor/seed{seed}/{net}.log",
    benchmark:
        "logs/benchmarks/train_sensorimotor/seed{seed}/{net}.tsv"
    resources:
        mem_mb=1000,
        runtime=30,
    shell:
        stage_command("train_sensorimotor")
