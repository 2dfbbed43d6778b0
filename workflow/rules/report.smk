# Tables, figures and the self-contained HTML report.


rule magnification_cases:
    input:
        code=code("magnification_cases"),
    output:
        MAGNIFICATION_CASES,
    params:
        **with_job(stage_param_functions("magnification_cases",
                                         part_of=lambda wildcards: wildcards.control)),
    log:
        "logs/magnification_cases/{control}_lambda{lambda_final}.log",
    benchmark:
        "logs/benchmarks/magnification_cases/{control}_lambda{lambda_final}.tsv"
    resources:
        mem_mb=500,
        runtime=30,
    shell:
        stage_command("magnification_cases")


rule magnification_check:
    input:
        cases=expand(MAGNIFICATION_CASES, control=config["magnification"]["controls"],
                     lambda_final=config["magnification"]["lambda_finals"]),
        code=code("magnification_check"),
    output:
        table="reports/tables/magnification.csv",
        verdicts=VERDICTS.format(source="magnification"),
    params:
        **with_job(),
    log:
        "logs/magnification_check.log",
    benchmark:
        "logs/benchmarks/magnification_check.tsv"
    shell:
        stage_command("magnification_check")


rule entropy_table:
    input:
        gases=expand(GAS, seed=SEEDS, net=NETS),
        paper="data/paper/table1.csv",
        code=code("entropy_table"),
    output:
        table="reports/tables/entropy.csv",
        by_seed="reports/tables/entropy_by_seed.csv",
        verdicts=VERDICTS.format(source="entropy"),
    params:
        **with_job(stage_params(config, "entropy_table")),
    log:
        "logs/entropy_table.log",
    benchmark:
        "logs/benchmarks/entropy_table.tsv"
    shell:
        stage_command("entropy_table")


rule gas_figures:
    input:
        gases=expand(GAS, seed=FIGURE_SEED, net=FIGURE_NETS),
        by_seed="reports/tables/entropy_by_seed.csv",
        scenario=config["scenario"],
        code=code("gas_figures"),
    output:
        prototypes="reports/figures/prototypes.png",
        entropy="reports/figures/entropy_traces.png",
    params:
        **with_job(
            nets=FIGURE_NETS,
            seed=FIGURE_SEED,
            fields=config["camera"]["receptive_fields"],
        ),
    log:
        "logs/gas_figures.log",
    benchmark:
        "logs/benchmarks/gas_figures.tsv"
    shell:
        stage_command("gas_figures")


rule behaviour_table:
    input:
        trials=expand(TRIALS, seed=SEEDS, net=NETS),
        gases=expand(GAS, seed=SEEDS, net=NETS),
        scenario=config["scenario"],
        claims=CLAIMS,
        code=code("behaviour_table"),
    output:
        metrics="reports/tables/trial_metrics.csv",
        table="reports/tables/behaviour.csv",
        by_seed="reports/tables/behaviour_by_seed.csv",
        figure3="reports/tables/figure3_counts.csv",
        verdicts=VERDICTS.format(source="behaviour"),
    params:
        **with_job(stage_params(config, "behaviour_table")),
    log:
        "logs/behaviour_table.log",
    benchmark:
        "logs/benchmarks/behaviour_table.tsv"
    shell:
        stage_command("behaviour_table")


rule behaviour_figures:
    input:
        trials=expand(TRIALS, seed=FIGURE_SEED, net=FIGURE_NETS),
        scenario=config["scenario"],
        code=code("behaviour_figures"),
    output:
        trials="reports/figures/trials.png",
    params:
        **with_job(
            nets=FIGURE_NETS,
            seed=FIGURE_SEED,
            body_diameter=config["robot"]["body_diameter"],
        ),
    log:
        "logs/behaviour_figures.log",
    benchmark:
        "logs/benchmarks/behaviour_figures.tsv"
    shell:
        stage_command("behaviour_figures")


# One job per net: a GIF takes longer than most stages, and the report waits for all of them.
rule animation:
    input:
        trials=lambda wildcards: TRIALS.format(seed=FIGURE_SEED, net=wildcards.net),
        gas=lambda wildcards: GAS.format(seed=FIGURE_SEED, net=wildcards.net),
        scenario=config["scenario"],
        code=code("animation"),
    output:
        "reports/figures/trial_{net}.gif",
    params:
        **with_job(
            seed=FIGURE_SEED,
            fields=config["camera"]["receptive_fields"],
            behaviour=config["behaviour"],
            body_diameter=config["robot"]["body_diameter"],
        ),
    log:
        "logs/animation/{net}.log",
    benchmark:
        "logs/benchmarks/animation/{net}.tsv"
    shell:
        stage_command("animation")


rule sweep_table:
    input:
        by_seed="reports/tables/entropy_by_seed.csv",
        metrics="reports/tables/trial_metrics.csv",
        code=code("sweep_table"),
    output:
        table="reports/tables/sweep.csv",
        verdicts=VERDICTS.format(source="sweep"),
    params:
        **with_job(
            base_nets={net: base_net(config, net) for net in NETS
                       if base_net(config, net) in swept_nets(config)},
        ),
    log:
        "logs/sweep_table.log",
    benchmark:
        "logs/benchmarks/sweep_table.tsv"
    shell:
        stage_command("sweep_table")


rule claims:
    input:
        # Every stage's verdicts; one more source of verdicts is one more entry here.
        sources=[VERDICTS.format(source=source) for source in VERDICT_SOURCES],
        code=code("claims"),
    output:
        "reports/tables/claims.csv",
    params:
        **with_job(),
    log:
        "logs/claims.log",
    benchmark:
        "logs/benchmarks/claims.tsv"
    shell:
        stage_command("claims")


rule table_figure:
    # A figure of the section list (mcng.report.sections) drawn from the tables it names.
    input:
        tables=lambda wildcards: TABLE_FIGURES[wildcards.figure].table_paths,
        code=table_figure_code,
    output:
        "reports/figures/{figure}.png",
    wildcard_constraints:
        figure="|".join(TABLE_FIGURES),
    params:
        **with_job(
            draw=lambda wildcards: TABLE_FIGURES[wildcards.figure].draw,
        ),
    log:
        "logs/table_figure/{figure}.log",
    benchmark:
        "logs/benchmarks/table_figure/{figure}.tsv"
    shell:
        stage_command("table_figure")


def report_files(wildcards):
    """Every table, figure and animation the page embeds, from the section list."""
    return report_inputs(config)


rule report:
    input:
        unpack(report_files),
        dimensions=expand(DIMENSION, seed=SEEDS),
        scenario=config["scenario"],
        templates=REPORT_TEMPLATES,
        code=code("report"),
    output:
        "reports/report.html",
    params:
        **with_job(
            config=config,
            benchmarks="logs/benchmarks",
        ),
    log:
        "logs/report.log",
    benchmark:
        "logs/benchmarks/report.tsv"
    shell:
        stage_command("report")
