#!/usr/bin/env bash
# Stop the single-node test SLURM started by tests/slurm/slurm_up.sh and remove
# its state. Safe to call when nothing runs or slurm_up.sh never ran (meant for
# `trap tests/slurm/slurm_down.sh EXIT`), so it never fails on "not there".
#
# It stops only what slurm_up.sh started: slurmd and slurmctld by the pid files
# in the state dir, munged only if slurm_up.sh started it (a munged that was
# already running is left alone). Installed packages and the munge key stay.
set -euo pipefail

STATE="${MCNG_SLURM_DIR:-${TMPDIR:-/tmp}/mcng-slurm}"
ETC_CONF=/etc/slurm/slurm.conf
MARK="# mcng-slurm"

export PATH="$PATH:/usr/sbin:/sbin"

log() { printf '[slurm_down] %s\n' "$*" >&2; }

[[ -d $STATE ]] || { log "nothing to do ($STATE absent)"; exit 0; }

exec 9>"$STATE/.lock"
flock -w 300 9 || { log "could not get $STATE/.lock; stopping anyway"; }

stop_pidfile() {  # $1 = name, $2 = pid file
    [[ -s $2 ]] || return 0
    local pid; pid="$(cat "$2")"
    if kill -0 "$pid" 2>/dev/null; then
        log "stopping $1 (pid $pid)"
        kill "$pid" 2>/dev/null || true
        for _ in $(seq 1 40); do kill -0 "$pid" 2>/dev/null || break; sleep 0.25; done
        kill -9 "$pid" 2>/dev/null || true
    fi
    rm -f "$2"
}

# Cancel leftover jobs first so slurmd does not leave job steps behind.
if [[ -f $STATE/etc/slurm.conf ]] && command -v scancel >/dev/null; then
    SLURM_CONF="$STATE/etc/slurm.conf" timeout 10 scancel --full --user=root \
        >/dev/null 2>&1 || true
fi
stop_pidfile slurmd "$STATE/run/slurmd.pid"
stop_pidfile slurmctld "$STATE/run/slurmctld.pid"

if [[ -f $STATE/munged.started-by-us ]]; then
    stop_pidfile munged /run/munge/munged.pid
fi

# The /etc/slurm/slurm.conf link, if it points into our state dir.
if [[ -L $ETC_CONF && "$(readlink "$ETC_CONF")" == "$STATE/"* ]]; then
    rm -f "$ETC_CONF"
fi
# The /etc/hosts line slurm_up.sh may have added.
if grep -q "$MARK\$" /etc/hosts 2>/dev/null; then
    # /etc/hosts can be a bind mount in containers: rewrite in place, no rename.
    hosts="$(grep -v "$MARK\$" /etc/hosts || true)"
    printf '%s\n' "$hosts" >/etc/hosts
fi

rm -rf "$STATE"
log "stopped; removed $STATE"
