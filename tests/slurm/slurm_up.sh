#!/usr/bin/env bash
# Bring up a real, single-node SLURM on this machine for tests.
#
#   Run as root (CI and the dev machines are root); needs no stdin.
#   Idempotent: a second run finds the daemons healthy and only re-checks them;
#   if the generated configuration changed (other CPU/memory, other hostname)
#   it restarts them with the new one.
#
# What it does, in order:
#   1. apt-get install slurm-wlm + munge if missing (apt-get update only then).
#   2. Make sure `hostname -s` resolves (adds a tagged /etc/hosts line if not).
#   3. munge: create the key if missing, start munged unless one already works.
#   4. Write slurm.conf into a state dir under $TMPDIR (default /tmp); one node =
#      this host, with CPUs/memory as `slurmd -C` reads them. No cgroups, no
#      accounting. /etc/slurm/slurm.conf is made a symlink to it so every SLURM
#      client (sinfo, sbatch, squeue, the Snakemake plugin) finds it without
#      SLURM_CONF; if a real /etc/slurm/slurm.conf exists we leave it alone and
#      you must export SLURM_CONF (printed at the end).
#   5. Start slurmctld and slurmd by hand (no systemd on these machines).
#   6. Wait for the node to be idle, then run one srun and one sbatch job.
#
# Environment knobs (all optional):
#   MCNG_SLURM_DIR   state dir           (default ${TMPDIR:-/tmp}/mcng-slurm)
#   MCNG_SLURM_WAIT  seconds to wait for the node / test jobs (default 60)
#
# Stop everything again with tests/slurm/slurm_down.sh.
set -euo pipefail

STATE="${MCNG_SLURM_DIR:-${TMPDIR:-/tmp}/mcng-slurm}"
WAIT="${MCNG_SLURM_WAIT:-60}"
CONF="$STATE/etc/slurm.conf"
LOGDIR="$STATE/log"
ETC_CONF=/etc/slurm/slurm.conf
MARK="# mcng-slurm"   # tags lines we add to shared system files, so down can remove them

# The daemons live in /usr/sbin, which a minimal (non-login) PATH may lack.
export PATH="$PATH:/usr/sbin:/sbin"

log() { printf '[slurm_up] %s\n' "$*" >&2; }
die() { log "ERROR: $*"; exit 1; }

[[ $(id -u) -eq 0 ]] || die "must run as root (installs packages, starts daemons)"

mkdir -p "$STATE"
# Several engineers share this machine and tree: serialise concurrent runs
# (they would fight over ports 6817/6818 and the same state dir). The daemons
# started below get `9>&-` so they do not inherit, and hold forever, this lock.
exec 9>"$STATE/.lock"
flock -w 300 9 || die "another slurm_up/slurm_down holds $STATE/.lock"

# --------------------------------------------------------------------------
# 1. Packages
# --------------------------------------------------------------------------
need_pkgs=()
for p in slurm-wlm munge; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' \
        || need_pkgs+=("$p")
done
if ((${#need_pkgs[@]})); then
    log "installing ${need_pkgs[*]} (apt-get update first; this is the slow part)"
    export DEBIAN_FRONTEND=noninteractive
    # The package scripts would try to start the daemons through init scripts,
    # with the package's default (absent) config. We start them ourselves, so
    # forbid that if the image does not already (Docker images ship one).
    tmp_policy=""
    if [[ ! -e /usr/sbin/policy-rc.d ]]; then
        printf '#!/bin/sh\nexit 101\n' >/usr/sbin/policy-rc.d
        chmod +x /usr/sbin/policy-rc.d
        tmp_policy=/usr/sbin/policy-rc.d
    fi
    # Output goes to a log (apt/debconf chatter on stderr is noise in CI);
    # shown only on failure.
    apt_log="$STATE/apt.log"
    if ! { apt-get update -qq &&
           apt-get install -y -qq --no-install-recommends \
               -o Dpkg::Options::=--force-confdef -o Dpkg::Options::=--force-confold \
               "${need_pkgs[@]}"; } >"$apt_log" 2>&1; then
        tail -n 30 "$apt_log" >&2
        [[ -n $tmp_policy ]] && rm -f "$tmp_policy"
        die "apt-get failed (full output: $apt_log)"
    fi
    [[ -n $tmp_policy ]] && rm -f "$tmp_policy"
fi
for b in munged slurmctld slurmd sinfo sbatch srun scontrol; do
    command -v "$b" >/dev/null || die "$b not found after install"
done

# --------------------------------------------------------------------------
# 2. Host name: SLURM insists that SlurmctldHost equals `hostname -s`, and
#    srun/slurmd look the name up. A fresh container may not resolve its own
#    name, so map it to loopback if needed (tagged, removed by slurm_down.sh).
# --------------------------------------------------------------------------
HOST="$(hostname -s)"
[[ -n $HOST ]] || die "empty hostname"
if ! getent hosts "$HOST" >/dev/null; then
    log "hostname $HOST does not resolve; adding it to /etc/hosts"
    [[ -z $(tail -c1 /etc/hosts) ]] || echo >>/etc/hosts   # file may lack a final newline
    printf '127.0.0.1 %s %s\n' "$HOST" "$MARK" >>/etc/hosts
fi

# --------------------------------------------------------------------------
# 3. munge (authentication between the SLURM daemons and clients)
# --------------------------------------------------------------------------
munge_ok() { munge -n 2>/dev/null | unmunge >/dev/null 2>&1; }

# munged is strict: key 0400/0600 owned by its user, dirs not group/other
# writable. The package creates the user and (usually) the key; re-assert the
# rest because we start it by hand instead of through systemd's tmpfiles.
install -d -o munge -g munge -m 0700 /etc/munge
install -d -o munge -g munge -m 0711 /var/lib/munge
install -d -o munge -g munge -m 0700 /var/log/munge
install -d -o munge -g munge -m 0755 /run/munge
if [[ ! -s /etc/munge/munge.key ]]; then
    log "creating munge key"
    if command -v mungekey >/dev/null; then
        mungekey --create --keyfile=/etc/munge/munge.key --force
    else
        dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
    fi
fi
chown munge:munge /etc/munge/munge.key
chmod 0400 /etc/munge/munge.key

if munge_ok; then
    log "munged already running"
else
    log "starting munged"
    # Stale socket/pid from a killed munged make it refuse to start.
    rm -f /run/munge/munge.socket.2 /run/munge/munge.socket.2.lock /run/munge/munged.pid
    runuser -u munge -- munged 9>&- || die "munged did not start; see /var/log/munge/munged.log"
    : >"$STATE/munged.started-by-us"
    for _ in $(seq 1 20); do munge_ok && break; sleep 0.5; done
    munge_ok || die "munged does not answer; see /var/log/munge/munged.log"
fi

# --------------------------------------------------------------------------
# 4. slurm.conf
# --------------------------------------------------------------------------
# `slurmd -C` prints the node line as slurmd itself will see the hardware, e.g.
#   NodeName=vm CPUs=2 Boards=1 SocketsPerBoard=1 CoresPerSocket=2 ThreadsPerCore=1 RealMemory=24105
# Using its numbers verbatim guarantees slurmd's registration matches the
# config (a larger RealMemory or CPU count would put the node in INVAL/DRAIN).
hw="$(slurmd -C 2>/dev/null | grep -m1 '^NodeName=')" || die "slurmd -C failed"
hw="${hw#NodeName=* }"           # drop NodeName=...; we set name and address ourselves
hw="${hw%% UpTime=*}"            # UpTime is on its own line in 22.05; strip it if not
mem="$(grep -o 'RealMemory=[0-9]*' <<<"$hw" | cut -d= -f2)"
[[ -n $mem ]] || die "could not read RealMemory from slurmd -C: $hw"

mkdir -p "$STATE/etc" "$STATE/ctld" "$STATE/spool" "$LOGDIR" "$STATE/run"
new_conf="$(cat <<EOF
# Generated by tests/slurm/slurm_up.sh -- a single-node test cluster. Do not edit.
ClusterName=mcng-test
# Must equal \`hostname -s\`; the address avoids depending on name resolution.
SlurmctldHost=$HOST(127.0.0.1)
# Root everywhere: a throw-away test cluster; avoids chown-ing the state dirs.
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
# The default (/bin/mail) is not installed; slurmctld logs an error without it.
MailProg=/bin/true

# No cgroups (not delegated here, and not needed): track job processes by
# parent pid, no task binding or containment.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none

# Accounting off: no slurmdbd. sacct therefore does not work; Snakemake's
# plugin must use squeue for status (see profiles/slurm/config.yaml).
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none

# Finished jobs stay visible to squeue/scontrol this long. The Snakemake
# plugin only trusts squeue for status when MinJobAge >= 3 x its 40 s initial
# check interval (120 s); below that it falls back to sacct, which fails here.
MinJobAge=300
# A node that was DOWN (e.g. slurmd restarted, or not yet up when slurmctld
# started) returns to service as soon as it registers with a valid config.
ReturnToService=2
SlurmdTimeout=60
SlurmctldTimeout=60
InactiveLimit=0
KillWait=10

# Schedule cores and memory, so two 1-CPU jobs share the node.
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
# Without a default, a job that asks for no memory gets the whole node.
DefMemPerCPU=1000

# Everything stateful lives under $STATE (removed by slurm_down.sh).
StateSaveLocation=$STATE/ctld
SlurmdSpoolDir=$STATE/spool
SlurmctldPidFile=$STATE/run/slurmctld.pid
SlurmdPidFile=$STATE/run/slurmd.pid
SlurmctldLogFile=$LOGDIR/slurmctld.log
SlurmdLogFile=$LOGDIR/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info

NodeName=$HOST NodeAddr=127.0.0.1 NodeHostname=$HOST $hw State=UNKNOWN
PartitionName=debug Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
)"

# Daemon helpers: pids come from the pid files named in our own config.
pid_alive() { [[ -s $1 ]] && kill -0 "$(cat "$1")" 2>/dev/null; }
stop_daemon() {  # $1 = pid file
    pid_alive "$1" || { rm -f "$1"; return 0; }
    local pid; pid="$(cat "$1")"
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 1 40); do kill -0 "$pid" 2>/dev/null || break; sleep 0.25; done
    kill -9 "$pid" 2>/dev/null || true
    rm -f "$1"
}

if [[ -f $CONF ]] && [[ "$(cat "$CONF")" == "$new_conf" ]]; then
    log "slurm.conf unchanged"
else
    if pid_alive "$STATE/run/slurmctld.pid" || pid_alive "$STATE/run/slurmd.pid"; then
        log "slurm.conf changed; restarting the daemons"
        stop_daemon "$STATE/run/slurmd.pid"
        stop_daemon "$STATE/run/slurmctld.pid"
    fi
    printf '%s\n' "$new_conf" >"$CONF"
    chmod 0644 "$CONF"
fi

# Make the config the default one for all SLURM clients.
export SLURM_CONF="$CONF"
mkdir -p /etc/slurm
if [[ -L $ETC_CONF || ! -e $ETC_CONF ]]; then
    ln -sfn "$CONF" "$ETC_CONF"
    conf_note="(linked from $ETC_CONF)"
else
    conf_note="(NOT linked: $ETC_CONF is a real file; export SLURM_CONF=$CONF)"
    log "NOTE: $ETC_CONF is a real file; leaving it. Use: export SLURM_CONF=$CONF"
fi
# No cgroup.conf: with proctrack/linuxproc and task/none slurmd (22.05) loads
# no cgroup plugin and does not look for one.

# --------------------------------------------------------------------------
# 5. Start the daemons
# --------------------------------------------------------------------------
if pid_alive "$STATE/run/slurmctld.pid"; then
    log "slurmctld already running (pid $(cat "$STATE/run/slurmctld.pid"))"
else
    log "starting slurmctld"
    # -i: ignore (absent or stale) saved state instead of refusing to start.
    slurmctld -f "$CONF" -i 9>&- || die "slurmctld did not start; see $LOGDIR/slurmctld.log"
fi
if pid_alive "$STATE/run/slurmd.pid"; then
    log "slurmd already running (pid $(cat "$STATE/run/slurmd.pid"))"
else
    log "starting slurmd"
    # -N: the node name to register as, so it never depends on how slurmd
    # would derive it from the hostname.
    slurmd -f "$CONF" -N "$HOST" 9>&- || die "slurmd did not start; see $LOGDIR/slurmd.log"
fi

# --------------------------------------------------------------------------
# 6. Wait for the node to be idle, then prove a job runs.
# --------------------------------------------------------------------------
state=""
for _ in $(seq 1 "$((WAIT * 2))"); do
    state="$(sinfo -h -n "$HOST" -o '%T' 2>/dev/null || true)"
    case "$state" in
        idle|mixed|allocated|completing) break ;;
        down*|drain*|*inval*)
            # A node DOWN from an earlier run (e.g. slurmd killed) is brought
            # back; ReturnToService=2 usually does this by itself.
            scontrol update NodeName="$HOST" State=RESUME >/dev/null 2>&1 || true ;;
    esac
    sleep 0.5
done
case "$state" in
    idle|mixed|allocated|completing) log "node $HOST is $state" ;;
    *) sinfo -N -l >&2 || true
       scontrol show node "$HOST" >&2 || true
       die "node $HOST not idle after ${WAIT}s (state: '${state:-none}'); logs in $LOGDIR" ;;
esac

out="$(timeout "$WAIT" srun -N1 -n1 -t 1 hostname)" \
    || die "srun test job failed; logs in $LOGDIR"
log "srun test job ran on: $out"
job_out="$STATE/sbatch-test.out"
rm -f "$job_out"
jid="$(timeout "$WAIT" sbatch --parsable -t 1 -o "$job_out" --wrap 'echo sbatch-ok')" \
    || die "sbatch submission failed; logs in $LOGDIR"
# Poll ourselves: `sbatch --wait` backs off to 8 s+ between checks.
jstate=""
for _ in $(seq 1 "$((WAIT * 4))"); do
    jstate="$(scontrol show job -o "$jid" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | cut -d= -f2 || true)"
    case "$jstate" in
        PENDING|CONFIGURING|RUNNING|COMPLETING|"") sleep 0.25 ;;
        *) break ;;
    esac
done
[[ $jstate == COMPLETED ]] || die "sbatch test job $jid ended as '${jstate:-unknown}'; logs in $LOGDIR"
grep -q sbatch-ok "$job_out" || die "sbatch test job $jid wrote no output to $job_out"
log "sbatch test job $jid completed"

cat >&2 <<EOF
[slurm_up] SLURM is up: node $HOST ($(grep -o 'CPUs=[0-9]*' <<<"$hw"), RealMemory=${mem} MB), partition debug
[slurm_up]   config : $CONF $conf_note
[slurm_up]   logs   : $LOGDIR/slurmctld.log  $LOGDIR/slurmd.log  /var/log/munge/munged.log
[slurm_up]   state  : $STATE
[slurm_up]   stop   : tests/slurm/slurm_down.sh
EOF
