# Competence and evaluation weights: the random transitions, then online steps in the simulator.
# One job per seed learns every net's (each net from its own random streams, so each file is
# what a job of its own would write): a job's start-up would otherwise cost about as much as a
# net's learning. An edit of one net's settings therefore reruns the seed's job for all nets.


rule train_sensorimotor:
    input:
        walk=RANDOM_WALK,
        gases=expand(GAS, net=CLOSED_GAS_NETS, allow_missing=True),
        scenario=config["scenario"],
        code=code("train_sensorimotor"),
    output:
        expand(SENSORIMOTOR, net=CLOSED_NETS, allow_missing=True),
    log:
        "logs/train_sensorimotor/seed{seed}.log",
    benchmark:
        "logs/benchmarks/train_sensorimotor/seed{seed}.tsv"
    resources:
        mem_mb=1000,
        runtime=30,
    params:
        **stage_params(config, "train_sensorimotor"),
    script:
        "../scripts/train_sensorimotor.py"
