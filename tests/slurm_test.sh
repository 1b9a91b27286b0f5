#!/usr/bin/env bash
# `rmpkit study --slurm` against a real Slurm: starts munge, slurmctld and slurmd on this machine as a one-node
# cluster (a generated configuration in a temporary directory, ports the kernel hands out, every daemon stopped by its
# PID at the end, also when a check fails) and
#   1. submits a small study with --slurm --submit, waits for the merge job and compares its table with the same study
#      run locally with --jobs;
#   2. makes one array task fail, checks that rmpkit merge names the missing shard and its commands and merges
#      nothing, runs the Slurm command it gives (that shard only, the merge after it) and compares the table again.
# Exits 77 (ctest: skipped) with the reason where Slurm cannot start: not root, or a package missing.
#   tests/slurm_test.sh RMPKIT SOURCE_DIR WORK_DIR
set -uo pipefail
export PATH=$PATH:/usr/sbin:/sbin  # the daemons, where a non-login root shell may not look
rmpkit=$1 source_dir=$2 work=$3
study=$source_dir/tests/studies/small_study.yaml

skip() { echo "skipped: $*"; exit 77; }
fail() { echo "FAILED: $*"; exit 1; }

[[ $(id -u) -eq 0 ]] || skip "needs root to start munged, slurmctld and slurmd (running as $(id -un))"
for tool in munged mungekey slurmctld slurmd sbatch squeue sinfo scancel python3; do
  command -v "$tool" >/dev/null ||
    skip "'$tool' is not installed (Debian: munge, slurmctld, slurmd, slurm-client; tools/install_dependencies.sh --tests)"
done

rm -rf "$work"
mkdir -p "$work"/{munge,state,spool}
chmod 700 "$work/munge"
pids=()
cleanup() {
  # Jobs first (their steps are not our children), then the daemons, each by its PID.
  if [[ -f $work/slurm.conf && ${#pids[@]} -gt 1 ]]; then
    SLURM_CONF=$work/slurm.conf scancel --quiet --full "--user=$(id -un)" 2>/dev/null
    for _ in $(seq 50); do
      [[ -z $(SLURM_CONF=$work/slurm.conf squeue -h 2>/dev/null) ]] && break
      sleep 0.2
    done
  fi
  for ((p = ${#pids[@]} - 1; p >= 0; --p)); do kill "${pids[p]}" 2>/dev/null; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null
  done
}
trap cleanup EXIT

free_port() { python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
host=$(hostname -s)
cat > "$work/slurm.conf" <<EOF
# A one-node cluster for tests/slurm_test.sh: no cgroups, no accounting, root runs everything.
ClusterName=rmpkit-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge/socket
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SwitchType=switch/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
DependencyParameters=kill_invalid_depend
SchedulerParameters=sched_interval=1
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=rmpkit Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$work/slurm.conf

mungekey --create --keyfile="$work/munge/key" >/dev/null 2>&1 || skip "mungekey could not make a key"
munged --foreground --force --key-file="$work/munge/key" --socket="$work/munge/socket" \
  --pid-file="$work/munge/pid" --log-file="$work/munge/log" --seed-file="$work/munge/seed" 2>>"$work/munge/log" &
pids+=($!)
for _ in $(seq 50); do [[ -S $work/munge/socket ]] && break; sleep 0.1; done
[[ -S $work/munge/socket ]] || skip "munged did not start: $(tail -n 3 "$work/munge/log")"
slurmctld -D -i -f "$work/slurm.conf" >>"$work/slurmctld.log" 2>&1 &
pids+=($!)
slurmd -D -f "$work/slurm.conf" >>"$work/slurmd.log" 2>&1 &
pids+=($!)
for _ in $(seq 150); do
  [[ $(sinfo -h -o %T 2>/dev/null) == idle ]] && break
  sleep 0.2
done
[[ $(sinfo -h -o %T 2>/dev/null) == idle ]] ||
  skip "the one-node cluster did not come up: slurmctld: $(tail -n 3 "$work/slurmctld.log"); slurmd: $(tail -n 3 "$work/slurmd.log")"
echo "slurm up: $(sinfo -h -o '%P %N %c CPUs %T')"

# Waits until the job has left the queue (done, failed or cancelled).
wait_for_job() {
  for _ in $(seq 600); do
    [[ -z $(squeue -h -j "$1" 2>/dev/null) ]] && return 0
    sleep 0.2
  done
  fail "job $1 still queued after 120 s: $(squeue -j "$1")"
}

"$rmpkit" study "$study" --jobs 2 --out "$work/local" >"$work/local.log" 2>&1 || fail "the local study: $(cat "$work/local.log")"

# 1. The whole study through Slurm: a 4-task array (one run each), then the merge.
started=$(date +%s.%N)
"$rmpkit" study "$study" --slurm --array-size 4 --cpus 1 --time 5 --partition rmpkit --submit --out "$work/cluster" \
  >"$work/submit.log" 2>&1 || fail "rmpkit study --slurm --submit: $(cat "$work/submit.log")"
cat "$work/submit.log"
merge_job=$(sed -n 's/.* and the merge as job \([0-9]*\) .*/\1/p' "$work/submit.log")
[[ -n $merge_job ]] || fail "no merge job id in: $(cat "$work/submit.log")"
wait_for_job "$merge_job"
echo "array and merge through Slurm: $(python3 -c "import time; print(f'{time.time() - $started:.1f}')") s"
[[ -f $work/cluster/study.csv ]] || fail "the merge job wrote no study.csv: $(cat "$work/cluster/slurm/merge.log" 2>&1)"
for i in 1 2 3 4; do [[ -f $work/cluster/study-shard-$i-of-4.csv ]] || fail "array task $i wrote no shard"; done
cmp "$work/local/study.csv" "$work/cluster/study.csv" || fail "the merged table differs from the local one"
cmp "$work/local/study.md" "$work/cluster/study.md" || fail "the merged study.md differs from the local one"
echo "case 1: the merged table of 4 Slurm shards equals the local --jobs 2 table"

# 2. One array task fails (its CSV's place is taken by a directory, so it cannot write it): merge must report it.
mkdir -p "$work/failing/study-shard-2-of-3.csv"
"$rmpkit" study "$study" --slurm --array-size 3 --submit --out "$work/failing" >"$work/submit2.log" 2>&1 ||
  fail "rmpkit study --slurm --submit: $(cat "$work/submit2.log")"
array_job=$(sed -n 's/submitted the array as job \([0-9]*\) .*/\1/p' "$work/submit2.log")
merge_job=$(sed -n 's/.* and the merge as job \([0-9]*\) .*/\1/p' "$work/submit2.log")
wait_for_job "$array_job"
wait_for_job "$merge_job"  # kill_invalid_depend: cancelled, since task 2 failed
[[ ! -e $work/failing/study.csv ]] || fail "a study.csv was merged although shard 2 failed"
[[ ! -e $work/failing/study-shard-2-of-3.csv.part ]] || fail "the failed task left its partial CSV behind"
"$rmpkit" merge "$work/failing" >"$work/merge2.out" 2>"$work/merge2.err"
code=$?
[[ $code -eq 2 ]] || fail "rmpkit merge of a study with a failed shard exited $code, expected 2"
expected="$work/failing: error: 1 of the 3 shards of $study are missing: 2 (failed, timed out or not run yet; nothing merged)
  run only those:
    rmpkit study $study --shard 2/3 --out $work/failing
  or on Slurm, the merge after them:
    array=\$(sbatch --parsable --array=2 $work/failing/slurm/shards.sbatch) && sbatch --dependency=afterok:\${array%%;*} $work/failing/slurm/merge.sbatch"
[[ $(cat "$work/merge2.err") == "$expected" ]] || fail "rmpkit merge said:
$(cat "$work/merge2.err")
expected:
$expected"
[[ ! -e $work/failing/study.csv ]] || fail "rmpkit merge wrote a study.csv although shard 2 is missing"
rmdir "$work/failing/study-shard-2-of-3.csv"
before=$(stat -c "%.9Y %n" "$work/failing/study-shard-1-of-3.csv" "$work/failing/study-shard-3-of-3.csv")
rerun=$(tail -n 1 "$work/merge2.err")
eval "$rerun" >"$work/rerun.log" 2>&1 || fail "the rerun command failed: $rerun: $(cat "$work/rerun.log")"
merge_job=$(tail -n 1 "$work/rerun.log" | awk '{print $NF}')
wait_for_job "$merge_job"
[[ -f $work/failing/study.csv ]] || fail "the rerun's merge job wrote no study.csv: $(cat "$work/failing/slurm/merge.log")"
cmp "$work/local/study.csv" "$work/failing/study.csv" || fail "the table after the rerun differs from the local one"
[[ $(stat -c "%.9Y %n" "$work/failing/study-shard-1-of-3.csv" "$work/failing/study-shard-3-of-3.csv") == "$before" ]] ||
  fail "shards 1 and 3 were written again by the rerun of shard 2"
echo "case 2: merge reported the failed shard 2, rerunning only it completed the table, equal to the local one"
