#!/usr/bin/env bash
# The "Beyond one machine" recipes of docs/statistics.md, run for real.
#   slurm:    starts a single-node SLURM cluster on this machine (Debian's
#             slurm-wlm and munge; its own config, state, ports and munge
#             socket in a temporary directory, so nothing system-wide is
#             touched), submits a study as a job array exactly as
#             docs/statistics.md writes it (--list to count, --index
#             $SLURM_ARRAY_TASK_ID per task), aggregates, and compares
#             summary.json, summary.csv and every curve byte for byte with a
#             local `qpole sweep`.
#   parallel: the same with GNU parallel (docs/statistics.md's line, -j 2).
# Exits 77 (CTest: skipped), with the reason, when the mode cannot run here:
# not root, a package missing, or slurmctld/slurmd not starting.
# Usage: cluster_test.sh slurm|parallel QPOLE_BINARY SOURCE_DIR
set -u
mode="$1"
q="$(realpath "$2")"
src="$(realpath "$3")"
work="$(mktemp -d)"
daemons=()  # pid files of what this test started
cleanup() {
  if [[ -f "$work/slurm.conf" ]]; then
    SLURM_CONF="$work/slurm.conf" scontrol shutdown >/dev/null 2>&1
    sleep 1
  fi
  local f
  for f in "${daemons[@]}"; do
    [[ -s "$f" ]] && kill "$(cat "$f")" 2>/dev/null
  done
  rm -rf "$work"
}
trap cleanup EXIT
cd "$work" || exit 1
fail=0
bad() { fail=1; echo "FAIL: $*"; }
skip() { echo "SKIP: $*"; exit 77; }

cat >study.toml <<EOF
[study]
name = "cluster"
description = "cluster_test.sh"
base = "$src/configs/seed/tabular.toml"
seed = 11
seeds = 2

[set]
tabular.episodes = 150
eval.episodes = 3
tabular.bins = [6, 6, 12, 12]
output.figures = false

[axes]
"tabular.alpha" = [0.1, 0.5]
EOF

same_summaries() {  # A B WHAT
  local f
  for f in summary.json summary.csv; do
    cmp -s "$1/$f" "$2/$f" || bad "$3: $f differs from the local sweep's"
  done
  for f in "$1"/curves/*.csv; do
    cmp -s "$f" "$2/curves/$(basename "$f")" || bad "$3: curves/$(basename "$f") differs"
  done
}

"$q" sweep study.toml --out local --jobs 2 -q >/dev/null 2>err || { cat err; bad "local sweep"; exit 1; }
n=$("$q" sweep study.toml --out shared --list | wc -l)
[[ "$n" -eq 4 ]] || bad "--list printed $n runs, want 4"

case "$mode" in
  parallel)
    command -v parallel >/dev/null || skip "GNU parallel is not installed (scripts/deps.sh installs it)"
    # docs/statistics.md's line.
    seq 0 $((n-1)) | parallel -j 2 "$q" sweep study.toml --out shared --index {} -q \
      >out 2>&1 || { cat out; bad "parallel exited non-zero"; }
    ;;
  slurm)
    [[ "$(id -u)" -eq 0 ]] || skip "needs root to start munged, slurmctld and slurmd"
    export PATH="$PATH:/usr/sbin"
    for b in munged mungekey slurmctld slurmd sbatch squeue scontrol sinfo; do
      command -v "$b" >/dev/null || skip "'$b' not found (scripts/deps.sh installs slurm-wlm and munge)"
    done
    mkdir -p munge state spool && chmod 700 munge
    mungekey -c -k "$work/munge/munge.key" >/dev/null 2>&1 || skip "mungekey failed"
    chmod 600 munge/munge.key
    daemons+=("$work/munge/munged.pid")
    munged -f --socket="$work/munge/munge.socket" --key-file="$work/munge/munge.key" \
      --pid-file="$work/munge/munged.pid" --log-file="$work/munge/munged.log" \
      --seed-file="$work/munge/seed" >/dev/null 2>&1 ||
      skip "munged does not start here: $(tail -n 2 munge/munged.log 2>/dev/null)"
    host="$(hostname -s)"
    port=$((20000 + ($$ % 10000) * 2))  # ports of this test only
    cat >slurm.conf <<EOF
ClusterName=qpoletest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$work/munge/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
PlugStackConfig=$work/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=qpole Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
    touch plugstack.conf
    export SLURM_CONF="$work/slurm.conf"
    daemons+=("$work/slurmd.pid" "$work/slurmctld.pid")
    slurmctld -c >/dev/null 2>&1 || skip "slurmctld does not start here: $(tail -n 3 slurmctld.log 2>/dev/null)"
    slurmd >/dev/null 2>&1 || skip "slurmd does not start here: $(tail -n 3 slurmd.log 2>/dev/null)"
    up=0
    for _ in $(seq 60); do
      if sinfo -h -o %T 2>/dev/null | grep -q idle; then up=1; break; fi
      sleep 1
    done
    [[ $up -eq 1 ]] || skip "the node never became idle: $(sinfo 2>&1 | tail -n 1); slurmd.log: $(tail -n 3 slurmd.log)"
    # docs/statistics.md's line (with each task's output kept here).
    jid=$(sbatch --parsable --array=0-$((n-1)) --output="$work/task-%a.out" \
      --wrap "$q sweep study.toml --out shared --index \$SLURM_ARRAY_TASK_ID -q") ||
      { bad "sbatch failed"; exit 1; }
    finished=0
    for _ in $(seq 600); do
      if [[ -z "$(squeue -h -j "$jid" 2>/dev/null)" ]]; then finished=1; break; fi
      sleep 1
    done
    [[ $finished -eq 1 ]] || { bad "the job array did not finish in 600 s"; squeue; exit 1; }
    # Every task exited 0 (job records stay for MinJobAge, 300 s).
    codes=$(scontrol show job "$jid" 2>/dev/null | grep -o ' ExitCode=[0-9:]*' | sort | uniq -c)
    tasks=$(scontrol show job "$jid" 2>/dev/null | grep -c ' ExitCode=0:0')
    [[ "$tasks" -eq "$n" ]] || { bad "want $n tasks with ExitCode=0:0, have: $codes"; cat task-*.out; }
    ;;
  *)
    echo "usage: cluster_test.sh slurm|parallel QPOLE_BINARY SOURCE_DIR" >&2
    exit 2
    ;;
esac

"$q" aggregate shared >/dev/null 2>err || { cat err; bad "aggregate"; }
same_summaries shared local "$mode"
[[ $fail -eq 0 ]] && echo "cluster_test $mode: $n runs, summaries byte-identical to the local sweep"
exit $fail
