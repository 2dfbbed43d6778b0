"""Stage summary: the run's headline results in Markdown, reports/summary.md."""

from mcng.common.io import write_text
from mcng.pipeline.stagelog import stage_log
from mcng.report.headline import headline_from_files
from mcng.report.summary import render_summary

with stage_log(snakemake.log[0]) as log:
    headline = headline_from_files(snakemake.input.entropy, snakemake.input.claims,
                                   snakemake.input.behaviour)
    text = render_summary(headline, source="reports/tables")
    write_text(snakemake.output[0], text)
    log.write(f"{snakemake.output[0]}: {len(text.splitlines())} lines\n")
