# The sensitivity run (config/sensitivity.yaml): every variant's stages are the default's rules
# (`use rule`) with the variant as a wildcard, their results under data/sensitivity/{variant}/
# and their logs under logs/sensitivity/{variant}/. A variant's job reads the default's file
# wherever the variant reuses it (the stage's params and files are the default's, and so is
# every result it reads: the rule by which Snakemake reruns an edited config's jobs), or an
# earlier variant's where the two compute the same result (the grid's variants of one collision
# penalty share their sensorimotor learning), so only the stages that differ run. A stage the plan replays (a reward variant's sensorimotor
# learning under the exploration policy) runs, but reads the default's results as its input
# replay= and learns the default's recorded paths again instead of simulating them. Without a
# sensitivity section nothing here is planned. The functions are in common.smk.


use rule collect as sensitivity_collect with:
    input:
        scenario=scenario_of,
        code=code("collect"),
    output:
        *variant_paths(rules.collect.output),
    log:
        variant_log(rules.collect.log[0]),
    benchmark:
        variant_log(rules.collect.benchmark)
    params:
        **variant_params("collect"),


use rule dimension as sensitivity_dimension with:
    input:
        walk=walk_of,
        code=code("dimension"),
    output:
        **variant_named_paths(rules.dimension.output),
    log:
        variant_log(rules.dimension.log[0]),
    benchmark:
        variant_log(rules.dimension.benchmark)
    params:
        **variant_params("dimension"),


use rule train_gas as sensitivity_train_gas with:
    input:
        walk=walk_of,
        dimension=variant_dimension,
        code=code("train_gas"),
    output:
        *variant_paths(rules.train_gas.output),
    log:
        variant_log(rules.train_gas.log[0]),
    benchmark:
        variant_log(rules.train_gas.benchmark)
    wildcard_constraints:
        variant=variant_pattern(FULL_NET_VARIANTS),
    params:
        **variant_params("train_gas"),


# A constants variant's gases: the literal nets and their plain net only (its own nets).
use rule sensitivity_train_gas as constants_train_gas with:
    output:
        expand(in_variant(GAS), net=CONSTANTS_GAS_NETS, allow_missing=True),
    wildcard_constraints:
        variant=variant_pattern(CONSTANTS_VARIANTS),


use rule train_sensorimotor as sensitivity_train_sensorimotor with:
    input:
        walk=walk_of,
        gases=lambda wildcards: gases_of(wildcards, [wildcards.seed]),
        scenario=scenario_of,
        replay=replayed_sensorimotor,
        code=code("train_sensorimotor"),
    output:
        *variant_paths(rules.train_sensorimotor.output),
    log:
        variant_log(rules.train_sensorimotor.log[0]),
    benchmark:
        variant_log(rules.train_sensorimotor.benchmark)
    params:
        **variant_params("train_sensorimotor"),


use rule trials as sensitivity_trials with:
    input:
        gases=lambda wildcards: gases_of(wildcards, [wildcards.seed]),
        sensorimotor=sensorimotor_of,
        scenario=scenario_of,
        code=code("trials"),
    output:
        **variant_named_paths(rules.trials.output),
    log:
        variant_log(rules.trials.log[0]),
    benchmark:
        variant_log(rules.trials.benchmark)
    params:
        **variant_params("trials"),


use rule entropy_table as sensitivity_entropy_table with:
    input:
        gases=lambda wildcards: gases_of(wildcards, SEEDS),
        paper="data/paper/table1.csv",
        code=code("entropy_table"),
    output:
        **variant_named_paths(rules.entropy_table.output),
    log:
        variant_log(rules.entropy_table.log[0]),
    benchmark:
        variant_log(rules.entropy_table.benchmark)
    params:
        **variant_params("entropy_table"),


use rule behaviour_table as sensitivity_behaviour_table with:
    input:
        trials=trials_of,
        gases=lambda wildcards: gases_of(wildcards, SEEDS),
        scenario=scenario_of,
        claims=CLAIMS,
        code=code("behaviour_table"),
    output:
        **variant_named_paths(rules.behaviour_table.output),
    log:
        variant_log(rules.behaviour_table.log[0]),
    benchmark:
        variant_log(rules.behaviour_table.benchmark)
    params:
        **variant_params("behaviour_table"),


use rule sensory_statistics as sensitivity_sensory_statistics with:
    input:
        walks=lambda wildcards: [walk_of(wildcards, seed) for seed in SEEDS],
        gases=lambda wildcards: gases_of(wildcards, SEEDS),
        scenario=scenario_of,
        code=code("sensory_statistics"),
    output:
        **variant_named_paths(rules.sensory_statistics.output),
    log:
        variant_log(rules.sensory_statistics.log[0]),
    benchmark:
        variant_log(rules.sensory_statistics.benchmark)
    params:
        **variant_params("sensory_statistics"),


use rule claims as sensitivity_claims with:
    input:
        sources=lambda wildcards: [
            variant_verdicts(wildcards.variant, source)
            for source in VARIANT_VERDICT_SOURCES
        ],
        code=code("claims"),
    output:
        *variant_paths(rules.claims.output),
    log:
        variant_log(rules.claims.log[0]),
    benchmark:
        variant_log(rules.claims.benchmark)


# The theory check of a variant of the constants map: the default's cases under its constants.
use rule magnification_cases as sensitivity_magnification_cases with:
    input:
        code=code("magnification_cases"),
    output:
        *variant_paths(rules.magnification_cases.output),
    log:
        variant_log(rules.magnification_cases.log[0]),
    benchmark:
        variant_log(rules.magnification_cases.benchmark)
    params:
        **variant_params(
            "magnification_cases", part_of=lambda wildcards: wildcards.control
        ),


# Every claim's verdict in the default and in each variant, and whether it is robust.
rule sensitivity_table:
    input:
        default=rules.claims.output[0],
        variants=[variant_claims(variant) for variant in AXIS_VARIANTS],
        code=code("sensitivity_table"),
    output:
        table="reports/tables/sensitivity.csv",
        summary="reports/tables/sensitivity_summary.csv",
    log:
        "logs/sensitivity_table.log",
    benchmark:
        "logs/benchmarks/sensitivity_table.tsv"
    params:
        sensitivity=config.get("sensitivity", {}),
    script:
        "../scripts/sensitivity_table.py"


# The contrast over the planner (config/contrast.yaml): per grid variant, side and controlled
# net, the seed-paired difference in collision rate against its plain net, and per difference
# the range of the grid's first axis over which it is below zero (mcng.experiment.contrast).
rule contrast_table:
    input:
        by_seed=[variant_by_seed(variant) for variant in GRID_VARIANTS],
        code=code("contrast_table"),
    output:
        table="reports/tables/contrast.csv",
        summary="reports/tables/contrast_summary.csv",
    log:
        "logs/contrast_table.log",
    benchmark:
        "logs/benchmarks/contrast_table.tsv"
    params:
        grid=config.get("sensitivity", {}).get("grid", {}),
        counterparts=plain_counterparts(config),
    script:
        "../scripts/contrast_table.py"


# The map of the literal rule's constants (config/constants.yaml): per point (the default and
# each variant) the theory check's controlled cases, the literal nets on the robot's data and
# their entropy traces, and the map's answers (mcng.experiment.constants).
rule constants_table:
    input:
        cases=[point_cases(point) for point in CONSTANTS_POINTS],
        entropy=[
            point_file(point, "reports/tables/entropy.csv", "entropy_table")
            for point in CONSTANTS_POINTS
        ],
        representation=[
            point_file(
                point, "reports/tables/representation.csv", "sensory_statistics"
            )
            for point in CONSTANTS_POINTS
        ],
        gases=[gas for point in CONSTANTS_POINTS for gas in point_literal_gases(point)],
        code=code("constants_table"),
    output:
        theory="reports/tables/constants_theory.csv",
        robot="reports/tables/constants_robot.csv",
        trace="reports/tables/constants_trace.csv",
        summary="reports/tables/constants_summary.csv",
    log:
        "logs/constants_table.log",
    benchmark:
        "logs/benchmarks/constants_table.tsv"
    params:
        points={point: point_config(point)["gas"] for point in CONSTANTS_POINTS},
        literal_nets={point: literal_nets(point) for point in CONSTANTS_POINTS},
        seeds=SEEDS,
    script:
        "../scripts/constants_table.py"
