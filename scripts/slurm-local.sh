#!/usr/bin/env bash
# A real single-node Slurm on this machine, for the cluster tests and CI
# (Debian 12: slurm-wlm 22.05 and munge; root; no systemd).
#
#   scripts/slurm-local.sh start    install if needed, configure, start munged,
#                                   slurmctld and slurmd, wait for an idle node
#   scripts/slurm-local.sh status   exit 0 when the controller answers
#   scripts/slurm-local.sh stop     cancel every job, stop the daemons that
#                                   `start` started, by their PIDs
#
# Every command is idempotent and asks nothing (safe with CI=true and no
# stdin). The daemons run in the foreground mode (-D) in the background of
# this script, their output in /var/log/slurm, their PIDs in $RUN_DIR; they
# hold none of the caller's file descriptors, so `cargo test` or CI never
# waits on them. A daemon that already answers but was not started here
# (started by hand, or by a real installation) is used and never stopped.
#
# The configuration is the machine's: its short hostname and the node line
# of `slurmd -C`, one partition `debug`. /etc/slurm/slurm.conf is written
# only when absent or written by this script before.
set -euo pipefail

RUN_DIR=${BEARING_SLURM_RUN_DIR:-/run/bearing-slurm}
LOG_DIR=/var/log/slurm
CONF=/etc/slurm/slurm.conf
MARKER="# Written by bearing-sweep scripts/slurm-local.sh; rewritten on every start."
# Seconds to wait for a daemon to answer, or to exit once signalled.
WAIT_S=${BEARING_SLURM_WAIT_S:-30}

say() { printf 'slurm-local: %s\n' "$*" >&2; }
die() {
    say "error: $*"
    exit 1
}

# The PID this script recorded for daemon $1, if that process still runs
# the daemon (a PID reused by another program does not count).
pid_of() {
    local file="$RUN_DIR/$1.pid" pid
    [[ -f $file ]] || return 1
    pid=$(<"$file")
    [[ $pid =~ ^[0-9]+$ ]] || return 1
    [[ $(cat "/proc/$pid/comm" 2>/dev/null) == "$1" ]] || return 1
    printf '%s\n' "$pid"
}

munge_answers() { munge -n </dev/null 2>/dev/null | unmunge >/dev/null 2>&1; }
controller_answers() { scontrol ping 2>/dev/null | grep -q 'is UP'; }
node_state() { sinfo --noheader --nodes="$HOST" --format=%T 2>/dev/null | head -n1; }

# Polls "$@" once a fifth of a second until it succeeds or WAIT_S pass.
wait_for() {
    local tries=$((WAIT_S * 5))
    while ((tries-- > 0)); do
        "$@" && return 0
        sleep 0.2
    done
    return 1
}

node_ready() { [[ $(node_state) =~ ^(idle|mixed|allocated|completing) ]]; }

# Starts daemon $1 with the command "${@:2}", which must exec the daemon
# itself in the foreground, so that $! is the daemon's PID.
launch() {
    local name=$1
    shift
    setsid "$@" </dev/null >>"$LOG_DIR/$name.out" 2>&1 &
    printf '%s\n' "$!" >"$RUN_DIR/$name.pid"
    say "started $name (pid $!)"
}

show_logs() {
    local file
    for file in "$LOG_DIR"/*.out "$LOG_DIR"/*.log; do
        [[ -f $file ]] || continue
        say "--- last lines of $file"
        tail -n 20 "$file" >&2 || true
    done
}

install_packages() {
    command -v slurmctld >/dev/null && command -v munged >/dev/null && return 0
    say "installing slurm-wlm and munge with apt-get"
    export DEBIAN_FRONTEND=noninteractive
    apt-get install -y -q slurm-wlm munge >/dev/null ||
        { apt-get update -q >/dev/null && apt-get install -y -q slurm-wlm munge >/dev/null; } ||
        die "apt-get install slurm-wlm munge failed"
}

write_conf() {
    if [[ -f $CONF ]] && ! grep -qF "$MARKER" "$CONF"; then
        die "$CONF exists and was not written by this script: not touching it (move it away to use a local test cluster)"
    fi
    local node
    node=$(slurmd -C | head -n1)
    [[ $node == "NodeName=$HOST "* ]] || die "unexpected \`slurmd -C\` output: $node"
    mkdir -p "$(dirname "$CONF")"
    cat >"$CONF.tmp" <<EOF
$MARKER
ClusterName=local
SlurmctldHost=$HOST
SlurmUser=slurm
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
# A cancelled task gets SIGKILL 5 s after SIGTERM (default 30 s).
KillWait=5
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmdSpoolDir=/var/spool/slurmd
StateSaveLocation=/var/spool/slurmctld
SlurmctldLogFile=$LOG_DIR/slurmctld.log
SlurmdLogFile=$LOG_DIR/slurmd.log
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/linux
$node State=UNKNOWN
PartitionName=debug Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
    mv "$CONF.tmp" "$CONF"
}

start() {
    [[ $(id -u) == 0 ]] || die "start needs root (daemons, /etc/slurm, /var/spool)"
    install_packages
    mkdir -p "$RUN_DIR" "$LOG_DIR" /var/spool/slurmctld /var/spool/slurmd
    chown slurm:slurm /var/spool/slurmctld "$LOG_DIR"

    if munge_answers; then
        pid_of munged >/dev/null || say "munged already answers (not started here)"
    else
        mkdir -p /run/munge
        chown munge:munge /run/munge
        # setpriv execs munged as the munge user without a parent process.
        launch munged setpriv --reuid=munge --regid=munge --init-groups \
            /usr/sbin/munged --foreground
        wait_for munge_answers || { show_logs; die "munged does not answer"; }
    fi

    if controller_answers; then
        pid_of slurmctld >/dev/null || say "slurmctld already answers (not started here)"
    else
        write_conf
        # -c: a clean test cluster, no jobs or node states from an earlier run.
        launch slurmctld /usr/sbin/slurmctld -D -c -i
        wait_for controller_answers || { show_logs; die "slurmctld does not answer"; }
    fi

    if ! pid_of slurmd >/dev/null && ! node_ready; then
        launch slurmd /usr/sbin/slurmd -D
    fi
    wait_for node_ready || { show_logs; die "node $HOST is not idle: state '$(node_state)'"; }
    say "node $HOST is $(node_state); partition debug"
}

# Sends SIGTERM to daemon $1 (by the PID start recorded), waits for it to
# exit, SIGKILL after WAIT_S.
stop_daemon() {
    local pid tries=$((WAIT_S * 5))
    if ! pid=$(pid_of "$1"); then
        rm -f "$RUN_DIR/$1.pid"
        return 0
    fi
    kill -TERM "$pid" 2>/dev/null || true
    while kill -0 "$pid" 2>/dev/null && ((tries-- > 0)); do sleep 0.2; done
    if kill -0 "$pid" 2>/dev/null; then
        say "$1 (pid $pid) ignored SIGTERM: SIGKILL"
        kill -KILL "$pid" 2>/dev/null || true
    fi
    rm -f "$RUN_DIR/$1.pid"
    say "stopped $1 (pid $pid)"
}

stop() {
    if pid_of slurmctld >/dev/null && controller_answers; then
        # Jobs of this test cluster only; none may outlive it.
        local jobs
        jobs=$(squeue --noheader --format=%A 2>/dev/null || true)
        if [[ -n $jobs ]]; then
            say "cancelling jobs: ${jobs//$'\n'/ }"
            # shellcheck disable=SC2086
            scancel $jobs 2>/dev/null || true
            wait_for queue_empty || say "jobs still in the queue: stopping anyway"
        fi
    fi
    stop_daemon slurmd
    stop_daemon slurmctld
    stop_daemon munged
}

queue_empty() { [[ -z $(squeue --noheader --format=%A 2>/dev/null) ]]; }

status() {
    local name pid
    for name in munged slurmctld slurmd; do
        if pid=$(pid_of "$name"); then
            say "$name: running (pid $pid)"
        else
            say "$name: not running (none started by this script)"
        fi
    done
    if controller_answers; then
        sinfo >&2
        return 0
    fi
    say "slurmctld does not answer"
    return 1
}

HOST=$(hostname -s)
case "${1:-}" in
start) start ;;
stop) stop ;;
status) status ;;
*)
    echo "usage: $0 start|stop|status" >&2
    exit 2
    ;;
esac
