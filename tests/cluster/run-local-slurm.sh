#!/usr/bin/env bash
# Run part of the workflow through a throw-away one-node SLURM cluster with profiles/slurm.
#
#   sudo tests/cluster/run-local-slurm.sh           # Debian/Ubuntu, as root; prints PASS or FAIL
#   sudo tests/cluster/run-local-slurm.sh all       # the whole quick workflow instead
#   sudo tests/cluster/run-local-slurm.sh TARGET... # or these targets
#
# Installs slurm-wlm and munge with apt if missing, then starts a private munged, slurmctld
# and slurmd (own config, key, socket, ports, state under $SCRATCH; no accounting, as on many
# small clusters), runs the quick config's model -> LQR -> short CFD chain, two figures and the
# growth-map study (its N checkpoint, one job per map row, the merge) on it with
# `snakemake --profile profiles/slurm`, checks the outputs and that every job went
# through SLURM, and stops only the daemons it started. Re-runnable: each run starts clean.
# Environment: SCRATCH (default /var/tmp/poiseuille-local-slurm), TIMEOUT (seconds, 1800).
set -euo pipefail

REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
SCRATCH=${SCRATCH:-/var/tmp/poiseuille-local-slurm}
TIMEOUT=${TIMEOUT:-1800}
VENV_BIN=$REPO/.venv/bin
PROFILE=$REPO/profiles/slurm
CLUSTER=$SCRATCH/cluster          # slurm.conf, munge key/socket, daemon state and logs
RUN=$SCRATCH/run                  # RUN/main = copy of the tracked files
PIDS=$CLUSTER/pids                # "name pid" per daemon this script started
DEFAULT_TARGETS=(results/models/N24.h5 results/synthesis/lqr_N24.h5 results/cfd/lqr_m1.h5
                 results/figures/fig02.png results/figures/fig03.png
                 results/studies/growth_map.png)  # one small study: checkpoint, chunks, merge
TARGETS=("${@:-${DEFAULT_TARGETS[@]}}")
# Our slurm.conf lives in $CLUSTER, but it must also be the default /etc/slurm/slurm.conf:
# the slurm-jobstep plugin removes every SLURM_* variable, SLURM_CONF included, from the
# environment of the `srun` it starts inside each job, and srun then finds no config.
# A pre-existing /etc/slurm/slurm.conf is moved aside and put back at exit.
export SLURM_CONF=$CLUSTER/slurm.conf
ETC_CONF=/etc/slurm/slurm.conf
ETC_BACKUP=$SCRATCH/etc-slurm.conf.orig
export PATH=$VENV_BIN:$PATH             # job steps find the venv's python/snakemake
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1

START=$(date +%s)
STATUS=FAIL
say() { printf '[local-slurm %4ss] %s\n' "$(( $(date +%s) - START ))" "$*"; }
die() { say "ERROR: $*"; exit 1; }

# --- stop what we started --------------------------------------------------------------
# A daemon is only killed if its PID was recorded by this script and its command line still
# names our cluster directory (so a recycled PID is never hit).
ours() { [[ -r /proc/$1/cmdline ]] && tr '\0' ' ' <"/proc/$1/cmdline" | grep -qF "$CLUSTER"; }
stop_daemons() {
    [[ -f $PIDS ]] || return 0
    if [[ -S $CLUSTER/munge/munge.socket ]] && command -v scancel >/dev/null; then
        timeout 10 scancel --name="$(cat "$RUN/run_id" 2>/dev/null || echo none)" 2>/dev/null || true
    fi
    local name pid
    for name in slurmd slurmctld munged; do
        while read -r n pid; do
            [[ $n == "$name" ]] && ours "$pid" || continue
            kill "$pid" 2>/dev/null || true
            for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
            kill -9 "$pid" 2>/dev/null || true
        done <"$PIDS"
    done
    rm -f "$PIDS"
}
restore_etc_conf() {
    if [[ -L $ETC_CONF && $(readlink "$ETC_CONF") == "$SLURM_CONF" ]]; then rm -f "$ETC_CONF"; fi
    if [[ -e $ETC_BACKUP && ! -e $ETC_CONF ]]; then mv "$ETC_BACKUP" "$ETC_CONF"; fi
}
finish() {
    local rc=$?
    stop_daemons
    restore_etc_conf
    [[ $STATUS == PASS && $rc -eq 0 ]] || { STATUS=FAIL; [[ $rc -ne 0 ]] || rc=1; }
    say "$STATUS (${SECONDS}s; logs in $CLUSTER/log, workflow copy in $RUN/main)"
    exit "$rc"
}
trap finish EXIT
trap 'exit 130' INT TERM

[[ $EUID -eq 0 ]] || die "run as root (installs packages, starts slurmd)"
[[ -x $VENV_BIN/snakemake ]] || die "no $VENV_BIN/snakemake: run 'make install' first"

# --- 1. packages -----------------------------------------------------------------------
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null \
   || ! command -v sbatch >/dev/null || ! command -v munged >/dev/null; then
    say "installing slurm-wlm and munge with apt"
    export DEBIAN_FRONTEND=noninteractive
    # Do not let the packages start their system services: we run our own daemons.
    made_policy=
    if [[ ! -e /usr/sbin/policy-rc.d ]]; then
        printf '#!/bin/sh\nexit 101\n' >/usr/sbin/policy-rc.d
        chmod 755 /usr/sbin/policy-rc.d
        made_policy=1
    fi
    apt-get update -q
    apt-get install -y -q -o Dpkg::Options::=--force-confold slurm-wlm munge
    [[ -z $made_policy ]] || rm -f /usr/sbin/policy-rc.d
fi
say "$(slurmctld -V), munge $(munged --version 2>&1 | awk '{print $2; exit}')"

# --- 2. a clean private cluster ----------------------------------------------------------
stop_daemons   # leftovers of an earlier run that was killed before its EXIT trap
rm -rf "$CLUSTER"
mkdir -p "$CLUSTER"/{log,state/ctld,state/d,munge}
chmod 700 "$CLUSTER/munge"
: >"$PIDS"

HOST=$(hostname -s)
# The node's real topology and memory, as slurmd sees it (else the node is drained).
NODE=$(slurmd -C 2>/dev/null | grep -m1 '^NodeName=' || true)
if [[ -z $NODE ]]; then
    NODE="NodeName=$HOST CPUs=$(nproc) RealMemory=$(free -m | awk '/^Mem:/{print $2}')"
fi
NODE=$(sed "s/^NodeName=[^ ]*/NodeName=$HOST/" <<<"$NODE")
NODE_CPUS=$(grep -o 'CPUs=[0-9]*' <<<"$NODE" | cut -d= -f2)

cat >"$SLURM_CONF" <<EOF
# One-node test cluster written by tests/cluster/run-local-slurm.sh
ClusterName=localcheck
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$CLUSTER/munge/munge.socket
StateSaveLocation=$CLUSTER/state/ctld
SlurmdSpoolDir=$CLUSTER/state/d
SlurmctldPidFile=$CLUSTER/state/slurmctld.pid
SlurmdPidFile=$CLUSTER/state/slurmd.pid
SlurmctldLogFile=$CLUSTER/log/slurmctld.log
SlurmdLogFile=$CLUSTER/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
# No accounting database: sacct cannot answer, squeue must (profile: slurm-status-command).
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
# squeue keeps finished jobs this long; the plugin needs >= 3 x its 40 s first poll delay.
MinJobAge=300
ReturnToService=2
SlurmdTimeout=60
$NODE NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=debug Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF

mkdir -p /etc/slurm
restore_etc_conf   # an earlier run killed before its EXIT trap
if [[ -e $ETC_CONF || -L $ETC_CONF ]]; then
    say "moving the existing $ETC_CONF aside to $ETC_BACKUP until exit"
    mv "$ETC_CONF" "$ETC_BACKUP"
fi
ln -s "$SLURM_CONF" "$ETC_CONF"

# --- 3. daemons --------------------------------------------------------------------------
# In their own sessions (setsid), so that a Ctrl-C reaches snakemake (which then cancels its
# SLURM jobs) but not the daemons, which the EXIT trap stops afterwards.
say "starting munged, slurmctld, slurmd ($HOST: ${NODE#NodeName=$HOST })"
dd if=/dev/urandom of="$CLUSTER/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$CLUSTER/munge/munge.key"
setsid munged --foreground --force --socket="$CLUSTER/munge/munge.socket" \
    --key-file="$CLUSTER/munge/munge.key" --pid-file="$CLUSTER/munge/munged.pid" \
    --seed-file="$CLUSTER/munge/munged.seed" --log-file="$CLUSTER/log/munged.log" \
    >>"$CLUSTER/log/munged.out" 2>&1 &
echo "munged $!" >>"$PIDS"
for _ in $(seq 50); do [[ -S $CLUSTER/munge/munge.socket ]] && break; sleep 0.2; done
[[ -S $CLUSTER/munge/munge.socket ]] || { cat "$CLUSTER"/log/munged.*; die "munged did not start"; }

setsid slurmctld -D -f "$SLURM_CONF" >>"$CLUSTER/log/slurmctld.out" 2>&1 &
echo "slurmctld $!" >>"$PIDS"
for _ in $(seq 100); do scontrol ping 2>/dev/null | grep -q UP && break; sleep 0.2; done
scontrol ping | grep -q UP || { tail -20 "$CLUSTER/log/slurmctld.log"; die "slurmctld not up"; }

setsid slurmd -D -f "$SLURM_CONF" -N "$HOST" >>"$CLUSTER/log/slurmd.out" 2>&1 &
echo "slurmd $!" >>"$PIDS"
state=
for _ in $(seq 120); do
    state=$(sinfo -h -N -n "$HOST" -o %T 2>/dev/null || true)
    [[ $state == idle ]] && break
    sleep 0.5
done
[[ $state == idle ]] || { sinfo -N -l; tail -20 "$CLUSTER/log/slurmd.log"; die "node not idle: $state"; }
say "cluster up: $(sinfo -h -o '%P %a %D %T %c cpus %m MB')"

# --- 4. the workflow through SLURM ---------------------------------------------------------
# Same layout as tests/test_workflow.py: RUN/main is a copy of the tracked files, alone in
# RUN (the workflow reads nothing outside the checkout).
rm -rf "$RUN"
mkdir -p "$RUN/main"
(cd "$REPO" && git ls-files -z | xargs -0 cp --parents -t "$RUN/main")
cd "$RUN/main"

say "snakemake --profile $PROFILE --configfile config/quick.yaml ${TARGETS[*]}"
set +e
# keep-successful-logs: the logs are this check's evidence; 10 s first poll: faster test;
# --cores: a group job must fit on this node (the profile allows 4 CPUs per group job).
# On timeout snakemake gets SIGINT, as from Ctrl-C, and cancels its SLURM jobs.
timeout -s INT -k 120 "$TIMEOUT" "$VENV_BIN/snakemake" --profile "$PROFILE" \
    --configfile config/quick.yaml --cores "$NODE_CPUS" \
    --slurm-keep-successful-logs --slurm-init-seconds-before-status-checks 10 \
    "${TARGETS[@]}" >"$RUN/snakemake.log" 2>&1
SM_RC=$?
set -e
grep -m1 -o 'SLURM run ID: [-_0-9a-zA-Z]*' "$RUN/snakemake.log" | awk '{print $4}' >"$RUN/run_id" || true
if [[ $SM_RC -ne 0 ]]; then
    tail -40 "$RUN/snakemake.log"
    [[ $SM_RC -ne 124 ]] || say "snakemake still running after ${TIMEOUT}s (status polling?)"
    die "snakemake exited with $SM_RC (full log: $RUN/snakemake.log)"
fi
say "snakemake done: $(grep -Eo '[0-9]+ of [0-9]+ steps \(100%\) done' "$RUN/snakemake.log" | tail -1)"

# --- 5. checks -------------------------------------------------------------------------------
CHECK=("${TARGETS[@]}")
[[ ${TARGETS[*]} != all ]] || mapfile -t CHECK < <(find results -type f \( -name '*.h5' \
    -o -name '*.png' -o -name '*.csv' \) | sort)
"$VENV_BIN/python" - "${CHECK[@]}" <<'EOF'
import sys
from pathlib import Path
import h5py
paths = [Path(p) for p in sys.argv[1:]]
assert paths, "no outputs"
for path in paths:
    assert path.stat().st_size > 0, f"{path} is empty"
    if path.suffix == ".h5":
        with h5py.File(path, "r") as f:
            assert len(f.keys()) + len(f.attrs) > 0, f"{path}: empty HDF5 file"
            what = f"HDF5 ok ({', '.join(sorted(f.keys()))[:60]})"
    else:
        what = f"{path.stat().st_size} bytes"
    if len(paths) <= 10:
        print(f"  {path}: {what}")
n_h5 = sum(p.suffix == ".h5" for p in paths)
print(f"  {len(paths)} outputs present, {n_h5} of them open as HDF5")
EOF

RUN_ID=$(cat "$RUN/run_id")
[[ -n $RUN_ID ]] || die "no 'SLURM run ID' in the snakemake log: not run by the slurm executor?"
if sacct -n >/dev/null 2>&1; then say "note: sacct works here (unexpected without slurmdbd)"
else say "sacct unavailable as expected ($(sacct -n 2>&1 | head -1))"; fi
# slurmctld still knows the finished jobs (MinJobAge) under the run ID as job name.
mapfile -t JOBS < <(squeue --states=all -h --name="$RUN_ID" -o '%i|%T|%k|%C cpu|%m|%l')
[[ ${#JOBS[@]} -gt 0 ]] || die "squeue knows no job named $RUN_ID"
printf '  slurm job %s\n' "${JOBS[@]}"
N_SUBMITTED=$(grep -cE 'has been submitted with SLURM jobid|Submitted array job' "$RUN/snakemake.log" || true)
N_DONE=$(printf '%s\n' "${JOBS[@]}" | grep -c '|COMPLETED|' || true)
[[ $N_DONE -eq ${#JOBS[@]} ]] || die "not every SLURM job COMPLETED"
[[ $N_DONE -eq $N_SUBMITTED ]] || die "$N_SUBMITTED submissions in the log, $N_DONE jobs in squeue"
N_LOGS=$(find .snakemake/slurm_logs -name '*.log' -type f | wc -l)
[[ $N_LOGS -eq $N_DONE ]] || die "$N_LOGS SLURM job logs for $N_DONE jobs"
[[ ${TARGETS[*]} == "${DEFAULT_TARGETS[*]}" || ${TARGETS[*]} == all ]] || {
    say "$N_DONE SLURM jobs COMPLETED"; STATUS=PASS; exit 0; }
for rule in model lqr cfd_run study_map_resolution growth_map_chunk growth_map; do
    # rule_<rule>/<wildcards>/<jobid>.log, or rule_<rule>/<jobid>.log for a rule without
    compgen -G ".snakemake/slurm_logs/rule_$rule/*/*.log" >/dev/null \
        || compgen -G ".snakemake/slurm_logs/rule_$rule/*.log" >/dev/null \
        || die "no SLURM log for rule $rule"
done
compgen -G ".snakemake/slurm_logs/group_report_linear*/*.log" >/dev/null \
    || die "the figures were not submitted as one report_linear group job"
grep -q 'Finished job' .snakemake/slurm_logs/rule_cfd_run/*/*.log \
    || die "the cfd_run job log does not show Snakemake finishing the job"
say "$N_DONE SLURM jobs COMPLETED, $N_LOGS job logs in $RUN/main/.snakemake/slurm_logs"
STATUS=PASS
