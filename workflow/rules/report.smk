# Tables, figures and the self-contained HTML report.


rule magnification_cases:
    input:
        code=code("magnification_cases"),
    output:
        MAGNIFICATION_CASES,
    log:
        "logs/magnification_cases/{control}_lambda{lambda_final}.log",
    benchmark:
        "logs/benchmarks/magnification_cases/{control}_lambda{lambda_final}.tsv"
    resources:
        mem_mb=500,
        runtime=30,
    params:
        **stage_param_functions(
            "magnification_cases", part_of=lambda wildcards: wildcards.control
        ),
    script:
        "../scripts/magnification_cases.py"


rule magnification_check:
    input:
        cases=expand(
            MAGNIFICATION_CASES,
            control=config["magnification"]["controls"],
            lambda_final=config["magnification"]["lambda_finals"],
        ),
        code=code("magnification_check"),
    output:
        table="reports/tables/magnification.csv",
        verdicts=VERDICTS.format(source="magnification"),
    log:
        "logs/magnification_check.log",
    benchmark:
        "logs/benchmarks/magnification_check.tsv"
    script:
        "../scripts/magnification_check.py"


rule entropy_table:
    input:
        gases=expand(GAS, seed=SEEDS, net=CLOSED_GAS_NETS),
        paper="data/paper/table1.csv",
        code=code("entropy_table"),
    output:
        table="reports/tables/entropy.csv",
        by_seed="reports/tables/entropy_by_seed.csv",
        verdicts=VERDICTS.format(source="entropy"),
    log:
        "logs/entropy_table.log",
    benchmark:
        "logs/benchmarks/entropy_table.tsv"
    params:
        **stage_params(config, "entropy_table"),
    script:
        "../scripts/entropy_table.py"


rule gas_figures:
    input:
        gases=expand(GAS, seed=FIGURE_SEED, net=FIGURE_GAS_NETS),
        by_seed="reports/tables/entropy_by_seed.csv",
        scenario=config["scenario"],
        code=code("gas_figures"),
    output:
        prototypes="reports/figures/prototypes.png",
        entropy="reports/figures/entropy_traces.png",
    log:
        "logs/gas_figures.log",
    benchmark:
        "logs/benchmarks/gas_figures.tsv"
    params:
        nets=FIGURE_GAS_NETS,
        seed=FIGURE_SEED,
        fields=config["camera"]["receptive_fields"],
    script:
        "../scripts/gas_figures.py"


rule behaviour_table:
    input:
        trials=expand(TRIALS, seed=SEEDS, net=NETS),
        gases=expand(GAS, seed=SEEDS, net=GAS_NETS),
        scenario=config["scenario"],
        claims=CLAIMS,
        code=code("behaviour_table"),
    output:
        metrics="reports/tables/trial_metrics.csv",
        table="reports/tables/behaviour.csv",
        by_seed="reports/tables/behaviour_by_seed.csv",
        figure3="reports/tables/figure3_counts.csv",
        verdicts=VERDICTS.format(source="behaviour"),
    log:
        "logs/behaviour_table.log",
    benchmark:
        "logs/benchmarks/behaviour_table.tsv"
    params:
        **stage_params(config, "behaviour_table"),
    script:
        "../scripts/behaviour_table.py"


rule behaviour_figures:
    input:
        trials=expand(TRIALS, seed=FIGURE_SEED, net=FIGURE_NETS),
        scenario=config["scenario"],
        code=code("behaviour_figures"),
    output:
        trials="reports/figures/trials.png",
    log:
        "logs/behaviour_figures.log",
    benchmark:
        "logs/benchmarks/behaviour_figures.tsv"
    params:
        nets=FIGURE_NETS,
        seed=FIGURE_SEED,
        body_diameter=config["robot"]["body_diameter"],
    script:
        "../scripts/behaviour_figures.py"


# One job per net: a GIF takes longer than most stages, and the report waits for all of them.
rule animation:
    input:
        trials=lambda wildcards: TRIALS.format(seed=FIGURE_SEED, net=wildcards.net),
        gas=lambda wildcards: GAS.format(seed=FIGURE_SEED, net=wildcards.net),
        scenario=config["scenario"],
        code=code("animation"),
    output:
        "reports/figures/trial_{net}.gif",
    log:
        "logs/animation/{net}.log",
    benchmark:
        "logs/benchmarks/animation/{net}.tsv"
    params:
        seed=FIGURE_SEED,
        fields=config["camera"]["receptive_fields"],
        behaviour=config["behaviour"],
        body_diameter=config["robot"]["body_diameter"],
    script:
        "../scripts/animation.py"


rule sweep_table:
    input:
        by_seed="reports/tables/entropy_by_seed.csv",
        metrics="reports/tables/trial_metrics.csv",
        code=code("sweep_table"),
    output:
        table="reports/tables/sweep.csv",
        verdicts=VERDICTS.format(source="sweep"),
    log:
        "logs/sweep_table.log",
    benchmark:
        "logs/benchmarks/sweep_table.tsv"
    params:
        base_nets={
            net: base_net(config, net)
            for net in NETS
            if base_net(config, net) in swept_nets(config)
        },
    script:
        "../scripts/sweep_table.py"


# Only with acting nets (config nets with learning: acting): the claims and the report read it.
rule learning_curves_table:
    input:
        curves=expand(LEARNING_CURVE, seed=SEEDS),
        code=code("learning_curves_table"),
    output:
        table="reports/tables/learning_curves.csv",
        steps="reports/tables/learning_steps.csv",
        verdicts=VERDICTS.format(source="learning_curves"),
    log:
        "logs/learning_curves_table.log",
    benchmark:
        "logs/benchmarks/learning_curves_table.tsv"
    params:
        closed=ACTING_CLOSED,
        closed_set_end=config["collect"]["transitions"],
    script:
        "../scripts/learning_curves_table.py"


rule claims:
    input:
        # Every stage's verdicts; one more source of verdicts is one more entry here.
        sources=[VERDICTS.format(source=source) for source in VERDICT_SOURCES],
        code=code("claims"),
    output:
        "reports/tables/claims.csv",
    log:
        "logs/claims.log",
    benchmark:
        "logs/benchmarks/claims.tsv"
    script:
        "../scripts/claims.py"


rule table_figure:
    # A figure of the section list (mcng.report.sections) drawn from the tables it names.
    input:
        tables=lambda wildcards: TABLE_FIGURES[wildcards.figure].table_paths,
        code=table_figure_code,
    output:
        "reports/figures/{figure}.png",
    log:
        "logs/table_figure/{figure}.log",
    benchmark:
        "logs/benchmarks/table_figure/{figure}.tsv"
    wildcard_constraints:
        figure="|".join(TABLE_FIGURES),
    params:
        draw=lambda wildcards: TABLE_FIGURES[wildcards.figure].draw,
    script:
        "../scripts/table_figure.py"


rule report:
    input:
        unpack(report_files),
        dimensions=expand(DIMENSION, seed=SEEDS),
        scenario=config["scenario"],
        templates=REPORT_TEMPLATES,
        code=code("report"),
    output:
        "reports/report.html",
    log:
        "logs/report.log",
    benchmark:
        "logs/benchmarks/report.tsv"
    params:
        config=config,
        benchmarks="logs/benchmarks",
    script:
        "../scripts/report.py"
