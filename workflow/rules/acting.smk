# Beyond the paper: nets that learn their map while acting (config/beyond.yaml), and the
# learning curve of every net against the steps it has lived. Only with acting nets.


if ACTING_NETS:

    rule learn_while_acting:
        # One job per seed learns every acting net's map and weights, each in its own loop and
        # from its own random streams.
        input:
            walk=RANDOM_WALK,
            scenario=config["scenario"],
            code=code("learn_while_acting"),
        output:
            gases=expand(GAS, net=ACTING_NETS, allow_missing=True),
            sensorimotor=expand(SENSORIMOTOR, net=ACTING_NETS, allow_missing=True),
            copies=expand(ACTING_COPIES, net=ACTING_NETS, allow_missing=True),
        log:
            "logs/learn_while_acting/seed{seed}.log",
        benchmark:
            "logs/benchmarks/learn_while_acting/seed{seed}.tsv"
        resources:
            mem_mb=1000,
            runtime=30,
        params:
            **stage_params(config, "learn_while_acting"),
        script:
            "../scripts/learn_while_acting.py"

    rule learning_curve:
        input:
            walk=RANDOM_WALK,
            dimension=dimension_input,
            closed_gases=[GAS.replace("{net}", net) for net in CURVE_GAS_NETS],
            closed_sensorimotor=[
                SENSORIMOTOR.replace("{net}", net)
                for net in config["learning_curve"]["nets"]
            ],
            acting_sensorimotor=expand(
                SENSORIMOTOR, net=ACTING_NETS, allow_missing=True
            ),
            acting_copies=expand(ACTING_COPIES, net=ACTING_NETS, allow_missing=True),
            scenario=config["scenario"],
            code=code("learning_curve"),
        output:
            LEARNING_CURVE,
        log:
            "logs/learning_curve/seed{seed}.log",
        benchmark:
            "logs/benchmarks/learning_curve/seed{seed}.tsv"
        resources:
            mem_mb=1000,
            runtime=60,
        params:
            **stage_params(config, "learning_curve"),
        script:
            "../scripts/learning_curve.py"
