# Snakemake profile: run the workflow through SLURM (snakemake-executor-plugin-slurm).
#
#   snakemake --profile profiles/slurm            # from the repo root
#
# Made for the single-node test cluster of tests/slurm/slurm_up.sh (partition
# "debug", accounting off); on a real cluster override slurm_partition and the
# status options below. Needs `pip install snakemake-executor-plugin-slurm`
# (the venv's snakemake 9 has no SLURM executor built in).
#
# Keys are snakemake's long command-line options without "--"; options of the
# plugin carry the "slurm-" prefix (`snakemake --help | grep -A2 -- --slurm-`).

executor: slurm
# Jobs in SLURM at once. The test node has 2 cores; on a cluster raise this.
jobs: 2

# Give NFS-like shared file systems time to show a job's outputs to the
# submitting host. Here the file system is local, so a few seconds suffice.
latency-wait: 10

# --- status queries ----------------------------------------------------------
# With accounting off (no slurmdbd) `sacct` exists but cannot answer, and the
# plugin's auto-detected default is sacct whenever the binary is installed.
# squeue sees finished jobs for MinJobAge seconds (300 in our slurm.conf); the
# plugin only honours squeue if MinJobAge >= 3 x the initial interval below,
# otherwise it silently falls back to sacct.
slurm-status-command: squeue
# First status check after this many seconds (plugin default 40, which makes
# every short job take >= 40 s); later checks back off by +10 s up to 180 s
# and reset to this value whenever a job finished.
slurm-init-seconds-before-status-checks: 5
# Keep the per-job SLURM logs (.snakemake/slurm_logs/rule_*/*/<jobid>.log);
# by default the plugin deletes them when a job succeeds.
slurm-keep-successful-logs: true

# --- resources ---------------------------------------------------------------
# Every job gets these unless its rule or set-resources says otherwise.
# runtime is in minutes (passed as sbatch -t); mem_mb as sbatch --mem.
default-resources:
  slurm_partition: debug
  mem_mb: 1000
  runtime: 30

# Per rule. First guesses (1000 MB, modest wall time) for the mcng stages; to
# be refined from the benchmark files in benchmarks/.
set-resources:
  collect:
    mem_mb: 1000
    runtime: 20
  dimension:
    mem_mb: 1000
    runtime: 10
  train_gas:
    mem_mb: 1000
    runtime: 30
  train_sensorimotor:
    mem_mb: 1000
    runtime: 30
  trials:
    mem_mb: 1000
    runtime: 20
  tables:
    mem_mb: 1000
    runtime: 5
  figures:
    mem_mb: 1000
    runtime: 10
  report:
    mem_mb: 1000
    runtime: 5

# Jobs inside SLURM run `<this python> -m snakemake`: with the default
# shared-fs-usage (all, incl. software-deployment) the plugin uses the
# submitting interpreter's absolute path (sys.executable), and sbatch
# --export=ALL hands the job the submitting shell's environment (PATH etc.).
# So start snakemake from the project venv; see tests/slurm/README.md.
printshellcmds: true
