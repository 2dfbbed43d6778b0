# The paper's premise on the random walks: clearance, kinds of situation, and where every
# net's prototypes sit on the clearance scale.


rule sensory_statistics:
    input:
        walks=expand(RANDOM_WALK, seed=SEEDS),
        gases=expand(GAS, seed=SEEDS, net=GAS_NETS),
        scenario=config["scenario"],
        code=code("sensory_statistics"),
    output:
        sensory="reports/tables/sensory.csv",
        histogram="reports/tables/clearance_histogram.csv",
        by_seed="reports/tables/representation_by_seed.csv",
        table="reports/tables/representation.csv",
        verdicts=VERDICTS.format(source="representation"),
        figure="reports/figures/sensory_statistics.png",
    log:
        "logs/sensory_statistics.log",
    benchmark:
        "logs/benchmarks/sensory_statistics.tsv"
    params:
        **stage_params(config, "sensory_statistics"),
    script:
        "../scripts/sensory_statistics.py"
