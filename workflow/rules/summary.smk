# The run's headline results in Markdown (mcng.report.summary), from three of the tables.


rule summary:
    input:
        entropy="reports/tables/entropy.csv",
        claims="reports/tables/claims.csv",
        behaviour="reports/tables/behaviour.csv",
        code=code("summary"),
    output:
        "reports/summary.md",
    log:
        "logs/summary.log",
    benchmark:
        "logs/benchmarks/summary.tsv"
    script:
        "../scripts/summary.py"
