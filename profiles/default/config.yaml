# Picked up automatically by `snakemake` (profiles/default/ next to the Snakefile).
# An interrupted run (Ctrl-C, SIGTERM, also SIGKILL) leaves no partial outputs (every file is
# written atomically), and its jobs are rerun on the next start without --rerun-incomplete by
# hand. Locks left by a hard kill are removed by workflow/rules/common.smk (mcng.pipeline.stale_locks).
rerun-incomplete: true
show-failed-logs: true
printshellcmds: false
