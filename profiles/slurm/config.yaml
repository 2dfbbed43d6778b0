# Snakemake profile: run the workflow through SLURM (snakemake-executor-plugin-slurm).
#
#   snakemake --profile profiles/slurm            # from the repo root
#
# Made for the single-node test cluster of tests/slurm/slurm_up.sh (partition
# "debug", accounting off); on a real cluster set slurm_partition (and
# slurm_account if your site wants one) under default-resources, raise jobs,
# and relax the status options below (see tests/slurm/CLUSTER.md). Needs
# `pip install -e ".[slurm]"` (snakemake-executor-plugin-slurm; Snakemake 8+
# has no SLURM executor built in).
#
# Keys are snakemake's long command-line options without "--"; options of the
# plugin carry the "slurm-" prefix (`snakemake --help | grep -A2 -- --slurm-`).

executor: slurm
# Jobs in SLURM at once (running or pending). More than the test node's 2 cores
# on purpose: SLURM starts a pending job the moment a core frees up, while
# Snakemake only notices finished jobs at its next status check (below), so a
# queue of ready jobs keeps the node busy between checks. The small config has
# 6 independent jobs per stage at most. On a cluster raise this (e.g. 100).
jobs: 8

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
# Seconds between status checks right after a job finished (plugin default 40,
# which makes every short job take >= 40 s). After a check that finds nothing
# finished the plugin adds 10 s (up to 180 s); any finished job resets it to
# this value. The small config's jobs take seconds, so 1 (the minimum) keeps
# the SLURM test short. It costs one squeue per second while jobs finish: fine
# on the test node; on a shared cluster use 20-40 to spare slurmctld.
slurm-init-seconds-before-status-checks: 1
# Keep the per-job SLURM logs (.snakemake/slurm_logs/rule_*/*/<jobid>.log);
# by default the plugin deletes them when a job succeeds.
slurm-keep-successful-logs: true

# --- resources ---------------------------------------------------------------
# runtime is in minutes (sbatch -t; SLURM kills the job when it is up), mem_mb
# in MB (sbatch --mem), threads become --cpus-per-task.
#
# Where the numbers come from: each job's peak memory (the last line of its log,
# logs/<rule>/**.log: the process's own high-water mark, VmHWM) and wall time
# (logs/benchmarks/<rule>/**.tsv, column s) in paper-scale runs on a 2-core
# machine (benchmarks/HISTORY.md): one seed, and the default's ten seeds for the stages
# that read every seed (their peak there from the benchmark files, which
# sample once a second, so a little low):
#
#   rule                  s        peak MB  ->  mem_mb  runtime
#   collect               15-26    220          900     10
#   dimension             1.5-2.3  132          700      5
#   train_gas             2.7-4    169          800      5    (s per net; one job trains all)
#   train_sensorimotor    6-11     206          900     10   (s per net; one job learns all)
#   trials                10-15    224          900     10
#   magnification_cases   26-34    247         1000     10
#   world_figures         6-12     259         1000      5
#   animation             5-9      246         1000      5
#   sensory_statistics    5-11     299         1100      5
#   learn_while_acting    23-90    284         1100     10   (config/beyond.yaml, loaded; two acting nets)
#   learning_curve        36-122   255         1000     10   (config/beyond.yaml, loaded; 6 nets x 6 points)
#   the other tables, figures and the report: at most 214 MB (gas_figures)
#   and 10 s; they get the default, 900 MB (behaviour_table 158 MB with ten
#   seeds, the report 154).
#
# mem_mb = 2.5 x peak, rounded up to 100 MB, + 300 MB: the peak is the stage's
# script alone, but a SLURM job also holds two Snakemake processes (the
# plugin's jobstep in the batch script and the job's own Snakemake under srun),
# about 130 MB each, and where SLURM enforces memory (cgroups) it counts them
# all. runtime: at least 5 min, even for stages of seconds, for Python start-up
# on a cold node and a slow shared file system; the longest stages get 10.
# Overshooting runtime costs little (at most a later start via backfill);
# undershooting kills the job.
#
# A larger config (more transitions, units or steps; see config/config.yaml)
# scales the times roughly linearly; rerun it once and read the logs' last
# lines and the benchmarks.
default-resources:
  slurm_partition: debug
  mem_mb: 900
  runtime: 10

set-resources:
  collect:             {mem_mb: 900, runtime: 10}
  dimension:           {mem_mb: 700, runtime: 5}
  train_gas:           {mem_mb: 800, runtime: 5}
  train_sensorimotor:  {mem_mb: 900, runtime: 10}
  trials:              {mem_mb: 900, runtime: 10}
  dimension_figure:    {mem_mb: 900, runtime: 5}
  world_figures:       {mem_mb: 1000, runtime: 5}
  magnification_cases: {mem_mb: 1000, runtime: 10}
  magnification_check: {mem_mb: 900, runtime: 5}
  entropy_table:       {mem_mb: 900, runtime: 5}
  gas_figures:         {mem_mb: 900, runtime: 5}
  behaviour_table:     {mem_mb: 900, runtime: 5}
  behaviour_figures:   {mem_mb: 900, runtime: 5}
  report:              {mem_mb: 900, runtime: 5}
  animation:           {mem_mb: 1000, runtime: 5}
  sensory_statistics:  {mem_mb: 1100, runtime: 5}
  # Beyond the paper (config/beyond.yaml): the acting nets and the learning curve.
  learn_while_acting:  {mem_mb: 1100, runtime: 10}
  learning_curve:      {mem_mb: 1000, runtime: 10}
  # The sensitivity run (config/sensitivity.yaml, config/contrast.yaml): each variant's stage is its default rule's
  # (the same script on the same amount of data), so it gets that rule's figures; the
  # sensitivity table reads small tables, as the report does.
  sensitivity_collect:             {mem_mb: 900, runtime: 10}
  sensitivity_dimension:           {mem_mb: 700, runtime: 5}
  sensitivity_train_gas:           {mem_mb: 800, runtime: 5}
  sensitivity_train_sensorimotor:  {mem_mb: 900, runtime: 10}
  sensitivity_trials:              {mem_mb: 900, runtime: 10}
  sensitivity_entropy_table:       {mem_mb: 900, runtime: 5}
  sensitivity_behaviour_table:     {mem_mb: 900, runtime: 5}
  sensitivity_sensory_statistics:  {mem_mb: 1100, runtime: 5}
  sensitivity_claims:              {mem_mb: 900, runtime: 5}
  sensitivity_table:               {mem_mb: 900, runtime: 5}
  # The contrast (config/contrast.yaml): its variants' stages are the ones above; its table
  # reads one small behaviour table per variant.
  contrast_table:                  {mem_mb: 900, runtime: 5}

# Every stage is single-threaded (src/ and workflow/scripts/ use no numba
# parallel=True, multiprocessing or thread pools), so one core each. The rules
# declare no threads: and would get 1 anyway; spelled out here so that a rule
# that starts using threads is given its cores in one visible place.
set-threads:
  collect: 1
  dimension: 1
  train_gas: 1
  train_sensorimotor: 1
  trials: 1
  dimension_figure: 1
  world_figures: 1
  magnification_cases: 1
  magnification_check: 1
  entropy_table: 1
  gas_figures: 1
  behaviour_table: 1
  behaviour_figures: 1
  report: 1
  animation: 1
  sensory_statistics: 1
  learn_while_acting: 1
  learning_curve: 1
  table_figure: 1
  sweep_table: 1
  claims: 1
  sensitivity_collect: 1
  sensitivity_dimension: 1
  sensitivity_train_gas: 1
  sensitivity_train_sensorimotor: 1
  sensitivity_trials: 1
  sensitivity_entropy_table: 1
  sensitivity_behaviour_table: 1
  sensitivity_sensory_statistics: 1
  sensitivity_claims: 1
  sensitivity_table: 1

# Jobs inside SLURM run `<this python> -m snakemake`: with the default
# shared-fs-usage (all, incl. software-deployment) the plugin uses the
# submitting interpreter's absolute path (sys.executable), and sbatch
# --export=ALL hands the job the submitting shell's environment (PATH etc.).
# So start snakemake from the project venv; see tests/slurm/README.md.
printshellcmds: true
