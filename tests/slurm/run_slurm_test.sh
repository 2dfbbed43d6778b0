#!/usr/bin/env bash
# The workflow through a real SLURM gives the same tables as a local run.
#
#   bash tests/slurm/run_slurm_test.sh          # as root; from anywhere
#
# 1. brings up the single-node SLURM of slurm_up.sh (torn down again by a trap,
#    pass or fail, with slurm_down.sh);
# 2. makes two throw-away workspaces of the repository (tests/workspace.py,
#    the same copies the workflow tests use);
# 3. runs the small config in one locally (snakemake -j2) and in the other
#    through SLURM (snakemake --profile profiles/slurm, -j from the profile);
#    both at once: the SLURM run mostly waits (sbatch, status polling), so the
#    local run's computing fills the gaps instead of adding to the wall time;
# 4. checks that every job of the SLURM run was a SLURM job -- a SLURM job id
#    in Snakemake's log, and that id allocated and completed with exit 0 in
#    slurmctld's own log -- and prints the ids;
# 5. checks that every CSV under reports/tables/ is byte-identical in both.
# Exits non-zero with a message saying what failed; prints timings.
#
# Environment knobs (all optional):
#   PYTHON                 the venv's python (default <repo>/.venv/bin/python);
#                          the SLURM jobs run this interpreter too
#   MCNG_SLURM_DIR         SLURM state dir, as for slurm_up.sh
#   MCNG_SLURM_RUN_TIMEOUT seconds each Snakemake run may take (default 600)
#   MCNG_KEEP_WORKSPACES=1 keep the workspaces even if the test passes
#                          (they are always kept when it fails)
set -euo pipefail

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
PY="${PYTHON:-$REPO/.venv/bin/python}"
RUN_TIMEOUT="${MCNG_SLURM_RUN_TIMEOUT:-600}"
# The same default as slurm_up.sh/slurm_down.sh; exported so all three agree.
export MCNG_SLURM_DIR="${MCNG_SLURM_DIR:-${TMPDIR:-/tmp}/mcng-slurm}"
CTLD_LOG="$MCNG_SLURM_DIR/log/slurmctld.log"
SMALL=(--configfile config/small.yaml)

log() { printf '[slurm_test] %s\n' "$*" >&2; }
die() { log "FAILED: $*"; exit 1; }
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f s", b - a }'; }

T0="$(now)"
WORK=""
LOCAL_PID=""

cleanup() {
    local rc=$?
    set +e   # clean up as far as possible, whatever fails on the way
    if [[ -n $LOCAL_PID ]] && kill -0 "$LOCAL_PID" 2>/dev/null; then
        log "stopping the local run (pid $LOCAL_PID)"
        kill -TERM "$LOCAL_PID" 2>/dev/null
        wait "$LOCAL_PID" 2>/dev/null
    fi
    if ((rc != 0)) && [[ -f $CTLD_LOG ]]; then
        log "last lines of $CTLD_LOG:"
        tail -n 20 "$CTLD_LOG" >&2
    fi
    # slurm_down.sh removes the state dir with SLURM's logs; keep a copy next
    # to the workspaces in case they are kept.
    if [[ -n $WORK && -d $WORK && -f $CTLD_LOG ]]; then
        cp "$CTLD_LOG" "$MCNG_SLURM_DIR/log/slurmd.log" "$WORK/" 2>/dev/null
    fi
    local t; t="$(now)"
    bash "$REPO/tests/slurm/slurm_down.sh" || log "WARNING: slurm_down.sh failed"
    log "timing: slurm_down $(since "$t")"
    if [[ -n $WORK && -d $WORK ]]; then
        if ((rc == 0)) && [[ ${MCNG_KEEP_WORKSPACES:-0} != 1 ]]; then
            rm -rf "$WORK"
        else
            log "workspaces kept for inspection: $WORK/{local,slurm}; logs of both runs and of SLURM in $WORK"
        fi
    fi
    log "timing: total $(since "$T0")"
    if ((rc == 0)); then log "PASSED"; else log "FAILED (exit $rc)"; fi
    exit "$rc"
}
trap cleanup EXIT
# Make a kill (e.g. the pytest wrapper's timeout) run the cleanup too.
trap 'exit 143' TERM
trap 'exit 130' INT

[[ -x $PY ]] || die "no python at $PY (make the venv, or set PYTHON)"
# The jobs inherit the submitting environment (sbatch --export=ALL); put the
# venv first so anything they start by name is the venv's.
PATH="$(dirname "$PY"):$PATH"
export PATH

# ----------------------------------------------------------------------------
# The SLURM executor plugin: CI installs only ".[test]", so add ".[slurm]"
# (the plugin and its jobstep executor) to this venv when it is missing.
# ----------------------------------------------------------------------------
if ! "$PY" -c 'import snakemake_executor_plugin_slurm' 2>/dev/null; then
    t="$(now)"
    log "installing the SLURM executor plugin: pip install -e \"${REPO}[slurm]\""
    "$PY" -m pip install --quiet -e "${REPO}[slurm]" || die "could not install ${REPO}[slurm]"
    log "timing: plugin install $(since "$t")"
fi

# ----------------------------------------------------------------------------
# SLURM
# ----------------------------------------------------------------------------
t="$(now)"
bash "$REPO/tests/slurm/slurm_up.sh" || die "slurm_up.sh could not bring SLURM up"
# Clients find the config through /etc/slurm/slurm.conf, unless that is a real
# file of the machine's own (then slurm_up.sh leaves it); this covers both.
export SLURM_CONF="$MCNG_SLURM_DIR/etc/slurm.conf"
[[ -f $CTLD_LOG ]] || die "no slurmctld log at $CTLD_LOG"
log "timing: slurm_up $(since "$t")"

# ----------------------------------------------------------------------------
# Workspaces
# ----------------------------------------------------------------------------
t="$(now)"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/mcng-slurm-test.XXXXXX")"
for name in local slurm; do
    "$PY" "$REPO/tests/workspace.py" make "$WORK/$name" \
        || die "could not make the workspace $WORK/$name"
done
log "timing: workspaces $(since "$t") ($WORK)"

# snakemake_in WORKSPACE: the command that runs Snakemake on the small config in
# WORKSPACE, with the workspace's own src/ on PYTHONPATH (tests/workspace.py
# run); the caller appends Snakemake's options. --foreground keeps timeout in
# our process group, so a kill of the group (Ctrl-C, the pytest wrapper's
# timeout) reaches Snakemake at once, which then cancels its jobs.
snakemake_in() {
    cmd=(timeout --foreground --kill-after=30 "$RUN_TIMEOUT"
         "$PY" "$REPO/tests/workspace.py" run "$1" "$PY" -m snakemake "${SMALL[@]}")
}

# ----------------------------------------------------------------------------
# The two runs, at the same time
# ----------------------------------------------------------------------------
LOCAL_LOG="$WORK/local.log"
SLURM_LOG="$WORK/slurm.log"
t_local="$(now)"
log "local run: snakemake -j2 ${SMALL[*]}  (log: $LOCAL_LOG)"
snakemake_in "$WORK/local"
# A plain command, not a function, in the background: $! is then timeout
# itself, which passes the cleanup's TERM on to Snakemake.
"${cmd[@]}" -j2 >"$LOCAL_LOG" 2>&1 &
LOCAL_PID=$!

t_slurm="$(now)"
log "SLURM run: snakemake --profile profiles/slurm ${SMALL[*]}  (log: $SLURM_LOG)"
snakemake_in "$WORK/slurm"
if ! "${cmd[@]}" --profile profiles/slurm >"$SLURM_LOG" 2>&1; then
    tail -n 60 "$SLURM_LOG" >&2
    die "the SLURM run failed (full log: $SLURM_LOG)"
fi
log "timing: SLURM run $(since "$t_slurm")"

if ! wait "$LOCAL_PID"; then
    LOCAL_PID=""
    tail -n 60 "$LOCAL_LOG" >&2
    die "the local run failed (full log: $LOCAL_LOG)"
fi
LOCAL_PID=""
# It may have finished long before the SLURM run: its end is the last write
# to its log (Snakemake's closing lines), not the moment we waited for it.
log "timing: local run $(awk -v a="$t_local" -v b="$(date -r "$LOCAL_LOG" +%s.%N)" \
    'BEGIN { printf "%.1f s", b - a }') (alongside the SLURM run, sharing the cores)"

# ----------------------------------------------------------------------------
# Did every job go through SLURM?  Evidence from both sides: Snakemake's
# "Job N has been submitted with SLURM jobid M" and slurmctld's own log of M
# being allocated and completing with exit status 0.
# ----------------------------------------------------------------------------
"$PY" - "$SLURM_LOG" "$LOCAL_LOG" "$CTLD_LOG" <<'PY' || die "not every job went through SLURM (see above)"
import re
import sys
from collections import Counter

slurm_log, local_log, ctld_log = (open(p, encoding="utf-8", errors="replace").read()
                                  for p in sys.argv[1:])


def jobs(text):
    """{snakemake job id: (rule, ran locally?)} from the "[local]rule NAME: ... jobid: N" blocks."""
    found, current = {}, None
    for line in text.splitlines():
        head = re.match(r"(local)?(?:rule|checkpoint) (\w+):$", line.strip())
        if head:
            current = (head.group(2), bool(head.group(1)))
            continue
        jobid = re.match(r"\s+jobid: (\d+)$", line)
        if jobid and current:
            found[int(jobid.group(1))] = current
            current = None
    return found


problems = []
slurm_jobs, local_jobs = jobs(slurm_log), jobs(local_log)
submitted = {int(a): int(b) for a, b in
             re.findall(r"Job (\d+) has been submitted with SLURM jobid (\d+)", slurm_log)}

def rules(found):
    return Counter(rule for rule, _ in found.values())


if not slurm_jobs:
    problems.append("the SLURM run's log lists no jobs")
if rules(slurm_jobs) != rules(local_jobs):
    problems.append(f"the runs had different jobs: SLURM {dict(rules(slurm_jobs))}, "
                    f"local {dict(rules(local_jobs))}")

remote = {j for j, (_, is_local) in slurm_jobs.items() if not is_local}
kept_local = sorted({rule for rule, is_local in slurm_jobs.values() if is_local})
if missing := sorted(remote - set(submitted)):
    problems.append("jobs without a SLURM job id: "
                    + ", ".join(f"{j} ({slurm_jobs[j][0]})" for j in missing))
if extra := sorted(set(submitted) - remote):
    problems.append(f"SLURM ids for jobs not in the job list: {extra}")
if len(set(submitted.values())) != len(submitted):
    problems.append("a SLURM job id was reported for two jobs")

print(f"[slurm_test] {len(submitted)} of {len(slurm_jobs)} jobs went to SLURM; "
      f"run by Snakemake itself (rules without an action, e.g. the target): "
      f"{', '.join(kept_local) or 'none'}", file=sys.stderr)
print("[slurm_test]   snakemake job -> SLURM job id : slurmctld log", file=sys.stderr)
for job, slurm_id in sorted(submitted.items(), key=lambda item: item[1]):
    started = re.search(rf"(?:Allocate|Started) JobId={slurm_id}\b", ctld_log)
    completed = re.search(rf"_job_complete: JobId={slurm_id} WEXITSTATUS 0\b", ctld_log)
    rule = slurm_jobs.get(job, ("?", False))[0]
    print(f"[slurm_test]   {job:>3} {rule:<20} -> {slurm_id:>5} : "
          f"{'allocated' if started else 'NOT ALLOCATED'}, "
          f"{'completed, exit 0' if completed else 'NOT COMPLETED WITH EXIT 0'}", file=sys.stderr)
    if not (started and completed):
        problems.append(f"SLURM job {slurm_id} ({rule}) is not allocated and completed "
                        f"with exit 0 in slurmctld's log")
print(f"[slurm_test] SLURM job ids: {' '.join(map(str, sorted(submitted.values())))}",
      file=sys.stderr)
for problem in problems:
    print(f"[slurm_test] {problem}", file=sys.stderr)
sys.exit(1 if problems else 0)
PY

# ----------------------------------------------------------------------------
# Same tables, byte for byte
# ----------------------------------------------------------------------------
list_tables() { (cd "$1/reports/tables" && find . -name '*.csv' -type f | sort); }
[[ -d $WORK/local/reports/tables && -d $WORK/slurm/reports/tables ]] \
    || die "a run left no reports/tables/"
local_tables="$(list_tables "$WORK/local")"
slurm_tables="$(list_tables "$WORK/slurm")"
[[ -n $local_tables ]] || die "the local run wrote no CSV under reports/tables/"
[[ $local_tables == "$slurm_tables" ]] \
    || die "different CSV files under reports/tables/: local [${local_tables//$'\n'/ }], SLURM [${slurm_tables//$'\n'/ }]"
differ=()
while IFS= read -r table; do
    cmp -s "$WORK/local/reports/tables/$table" "$WORK/slurm/reports/tables/$table" \
        || differ+=("${table#./}")
done <<<"$local_tables"
((${#differ[@]} == 0)) || die "CSV files differ between the local and the SLURM run: ${differ[*]}"
log "$(wc -l <<<"$local_tables") CSV files under reports/tables/ are byte-identical: ${local_tables//$'\n'/ }"
