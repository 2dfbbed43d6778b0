#!/usr/bin/env bash
# The workflow through a real SLURM gives the same tables as a local run.
#
#   bash tests/slurm/run_slurm_test.sh          # as root; from anywhere
#
# 1. brings up the single-node SLURM of slurm_up.sh (torn down again by a trap,
#    pass or fail, with slurm_down.sh);
# 2. makes throw-away workspaces of the repository (tests/workspace.py, the
#    same copies the workflow tests use);
# 3. runs the small config in one through SLURM (snakemake --profile
#    profiles/slurm, -j from the profile) and, unless MCNG_SLURM_REFERENCE names
#    a finished local run to compare with, in another locally (snakemake -j2),
#    both at once: the SLURM run mostly waits (sbatch, status polling), so the
#    local run's computing fills the gaps instead of adding to the wall time;
# 4. checks that every job of the SLURM run was a SLURM job -- a SLURM job id
#    in Snakemake's log, and that id allocated and completed with exit 0 in
#    slurmctld's own log -- and prints the ids;
# 5. checks that every CSV under reports/tables/ is byte-identical in both
#    (with MCNG_SLURM_REMAKE: every file the SLURM run wrote).
# By default the whole small pipeline; MCNG_SLURM_TARGETS narrows it to some
# targets (the pytest wrapper: the tables of every kind of job, per seed, per
# net, per seed for all nets and across seeds, without the figures).
# Exits non-zero with a message saying what failed; prints timings.
#
# Environment knobs (all optional):
#   PYTHON                 the venv's python (default <repo>/.venv/bin/python);
#                          the SLURM jobs run this interpreter too
#   MCNG_SLURM_DIR         SLURM state dir, as for slurm_up.sh
#   MCNG_SLURM_RUN_TIMEOUT seconds each Snakemake run may take (default 600)
#   MCNG_SLURM_REFERENCE   a workspace in which the small config has run
#                          locally (the pytest wrapper passes the workflow
#                          tests' shared run): its tables are the local side,
#                          and no local run is made here
#   MCNG_SLURM_TARGETS     Snakemake targets, space-separated (default: none,
#                          i.e. the whole pipeline); the SLURM run must run
#                          exactly the jobs a dry run plans for them
#   MCNG_SLURM_REMAKE      with MCNG_SLURM_REFERENCE: paths of that run
#                          (space-separated, relative), e.g. one seed's
#                          results; the SLURM workspace is then a copy of the
#                          finished reference run without them (nor the
#                          targets), so the SLURM run remakes them and the
#                          targets (a resumed run), and every file it wrote
#                          must be byte-identical to the reference's
#   MCNG_SLURM_OVERLAYS    config overlays after config/small.yaml, space-separated
#                          (e.g. config/beyond.yaml: the open problems' stages
#                          through SLURM); both runs take them
#   MCNG_KEEP_WORKSPACES=1 keep the workspaces even if the test passes
#                          (they are always kept when it fails)
set -euo pipefail

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
PY="${PYTHON:-$REPO/.venv/bin/python}"
RUN_TIMEOUT="${MCNG_SLURM_RUN_TIMEOUT:-600}"
# The same default as slurm_up.sh/slurm_down.sh; exported so all three agree.
export MCNG_SLURM_DIR="${MCNG_SLURM_DIR:-${TMPDIR:-/tmp}/mcng-slurm}"
CTLD_LOG="$MCNG_SLURM_DIR/log/slurmctld.log"
read -r -a OVERLAYS <<<"${MCNG_SLURM_OVERLAYS:-}"
SMALL=(--configfile config/small.yaml "${OVERLAYS[@]}")
read -r -a TARGETS <<<"${MCNG_SLURM_TARGETS:-}"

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
            log "workspaces kept for inspection: $WORK/ (slurm, and local unless MCNG_SLURM_REFERENCE was given); logs of the runs and of SLURM in $WORK"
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
REFERENCE="${MCNG_SLURM_REFERENCE:-}"
read -r -a REMAKE <<<"${MCNG_SLURM_REMAKE:-}"
if ((${#REMAKE[@]})); then
    [[ -n $REFERENCE ]] || die "MCNG_SLURM_REMAKE needs MCNG_SLURM_REFERENCE (the run to copy)"
    for path in "${REMAKE[@]}"; do
        [[ $path != /* && $path != *..* ]] \
            || die "MCNG_SLURM_REMAKE: '$path' is not a path inside the workspace"
        [[ -e $REFERENCE/$path ]] || die "MCNG_SLURM_REMAKE: '$path' is not in $REFERENCE"
    done
    # cp -a keeps the modification times and .snakemake/'s records, so Snakemake sees the
    # copy as the finished run it is, less what is removed.
    cp -a "$REFERENCE" "$WORK/slurm" || die "could not copy $REFERENCE to $WORK/slurm"
    # The targets go too: Snakemake does not remake a missing intermediate file for a target
    # that exists and is newer than the inputs still there.
    for path in "${REMAKE[@]}" "${TARGETS[@]}"; do rm -rf "${WORK:?}/slurm/$path"; done
    log "SLURM workspace: a copy of $REFERENCE without ${REMAKE[*]} ${TARGETS[*]}"
else
    names=(slurm)
    [[ -n $REFERENCE ]] || names+=(local)
    for name in "${names[@]}"; do
        "$PY" "$REPO/tests/workspace.py" make "$WORK/$name" \
            || die "could not make the workspace $WORK/$name"
    done
fi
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
# The local run (made here, alongside the SLURM run, or reused) and the SLURM run
# ----------------------------------------------------------------------------
SLURM_LOG="$WORK/slurm.log"
if [[ -n $REFERENCE ]]; then
    LOCAL_DIR="$REFERENCE"
    [[ -d $LOCAL_DIR/reports/tables ]] \
        || die "MCNG_SLURM_REFERENCE=$REFERENCE has no reports/tables/: run the small config there first"
    log "local run: the finished run in $LOCAL_DIR"
else
    LOCAL_DIR="$WORK/local"
    LOCAL_LOG="$WORK/local.log"
    t_local="$(now)"
    log "local run: snakemake -j2 ${SMALL[*]}  (log: $LOCAL_LOG)"
    snakemake_in "$LOCAL_DIR"
    # A plain command, not a function, in the background: $! is then timeout
    # itself, which passes the cleanup's TERM on to Snakemake.
    "${cmd[@]}" -j2 "${TARGETS[@]}" >"$LOCAL_LOG" 2>&1 &
    LOCAL_PID=$!
fi

# What the SLURM run must run: the jobs a dry run plans for the targets there.
PLAN_LOG="$WORK/plan.log"
snakemake_in "$WORK/slurm"
"${cmd[@]}" -n "${TARGETS[@]}" >"$PLAN_LOG" 2>&1 || die "the dry run failed (log: $PLAN_LOG)"
grep -q "^Job stats:" "$PLAN_LOG" || die "the dry run plans no job (log: $PLAN_LOG)"

# Files older than this are the copied reference's (MCNG_SLURM_REMAKE), not the SLURM run's.
touch "$WORK/slurm-start"
t_slurm="$(now)"
log "SLURM run: snakemake --profile profiles/slurm ${SMALL[*]} ${TARGETS[*]}  (log: $SLURM_LOG)"
if ! "${cmd[@]}" --profile profiles/slurm "${TARGETS[@]}" >"$SLURM_LOG" 2>&1; then
    tail -n 60 "$SLURM_LOG" >&2
    die "the SLURM run failed (full log: $SLURM_LOG)"
fi
log "timing: SLURM run $(since "$t_slurm")"

if [[ -n $LOCAL_PID ]]; then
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
fi

# ----------------------------------------------------------------------------
# Did the SLURM run run the planned jobs, and every one through SLURM?
# Evidence from both sides: Snakemake's "Job N has been submitted with SLURM
# jobid M" and slurmctld's own log of M being allocated and completing with
# exit status 0.
# ----------------------------------------------------------------------------
"$PY" - "$SLURM_LOG" "$PLAN_LOG" "$CTLD_LOG" <<'PY' || die "not every planned job went through SLURM (see above)"
import re
import sys
from collections import Counter

slurm_log, plan_log, ctld_log = (open(p, encoding="utf-8", errors="replace").read()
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
slurm_jobs, planned_jobs = jobs(slurm_log), jobs(plan_log)
submitted = {int(a): int(b) for a, b in
             re.findall(r"Job (\d+) has been submitted with SLURM jobid (\d+)", slurm_log)}

def rules(found):
    return Counter(rule for rule, _ in found.values())


if not slurm_jobs:
    problems.append("the SLURM run's log lists no jobs")
if rules(slurm_jobs) != rules(planned_jobs):
    problems.append(f"the SLURM run's jobs are not the planned ones: SLURM "
                    f"{dict(rules(slurm_jobs))}, planned {dict(rules(planned_jobs))}")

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
if ((${#REMAKE[@]})); then
    # Everything the SLURM run wrote: the remade files and the targets' tables (the rest of
    # the workspace is the reference's own copy, the same by construction).
    what="files the SLURM run wrote"
    compared="$(cd "$WORK/slurm" && find data reports -type f -newer "$WORK/slurm-start" | sort)"
    for path in "${REMAKE[@]}"; do
        [[ -e $WORK/slurm/$path ]] || die "the SLURM run did not remake $path"
    done
else
    what="CSV files under reports/tables/"
    list_tables() { (cd "$1" && find reports/tables -name '*.csv' -type f 2>/dev/null | sort); }
    compared="$(list_tables "$WORK/slurm")"
    if ((${#TARGETS[@]} == 0)); then
        local_tables="$(list_tables "$LOCAL_DIR")"
        [[ $local_tables == "$compared" ]] \
            || die "different CSV files under reports/tables/: local [${local_tables//$'\n'/ }], SLURM [${compared//$'\n'/ }]"
    fi
fi
[[ -n $compared ]] || die "the SLURM run wrote no $what"
differ=()
while IFS= read -r file; do
    cmp -s "$LOCAL_DIR/$file" "$WORK/slurm/$file" || differ+=("$file")
done <<<"$compared"
((${#differ[@]} == 0)) || die "files differ between (or missing from) the local and the SLURM run: ${differ[*]}"
log "$(wc -l <<<"$compared") $what are byte-identical to the local run's: ${compared//$'\n'/ }"
