# Picked up automatically by `snakemake` (profiles/default/ next to the Snakefile).
# An interrupted run (Ctrl-C, SIGTERM, also SIGKILL) leaves no partial outputs (every file is
# written atomically), and its jobs are rerun on the next start without --rerun-incomplete by
# hand. A run killed hard (SIGKILL, out of memory, power cut) leaves Snakemake's locks behind:
# once it is surely dead, `snakemake --unlock` removes them, and the next run goes on.
rerun-incomplete: true
show-failed-logs: true
printshellcmds: false
