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
        world=world_params(),
        settings=online_learning_settings(config),
    log:
        "logs/train_sensorimotor/seed{seed}/{net}.log",
    benchmark:
        "logs/benchmarks/train_sensorimotor/seed{seed}/{net}.tsv"
    resources:
        mem_mb=1000,
        runtime=30,
    script:
        "../scripts/train_sensorimotor.py"
