#!/usr/bin/env bash
# Smoke test of tests/slurm/cluster.sh on a real one-node Slurm cluster:
#   1. a trivial 4-task job array and a job depending on it (afterok) that
#      concatenates the tasks' outputs;
#   2. a 4-task array (sleep 5) with one task cancelled while it runs; the
#      cancelled task is found from its missing output (no sacct) and that
#      index alone is resubmitted.
# Prints the daemons' start-up time, the overhead per task and the total time.
# Whatever happens, the cluster is stopped and no daemon may be left running.
# shellcheck disable=SC2016  # the --wrap scripts expand $SLURM_* in the job
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
cluster=$here/cluster.sh

now() { local t=${EPOCHREALTIME//[.,]/}; echo $((t / 1000)); } # ms
secs() { printf '%d.%03d s' $(($1 / 1000)) $(($1 % 1000)); }
fail() { echo "smoke: FAIL: $*" >&2; exit 1; }

# Live (not zombie) Slurm/munge processes; those present before the test
# are not ours and do not count as left over.
live() { pgrep -r D,I,R,S,T,t,W 'munged|slurm' | sort || true; }
before=$(live)

tmp=$(mktemp -d)
cleanup() {
    local rc=$? left f
    trap - EXIT
    "$cluster" stop "$tmp/cluster" || rc=1
    left=$(comm -13 <(echo "$before") <(live))
    if [[ -n $left ]]; then
        echo "smoke: FAIL: left running:" >&2
        ps -o pid,stat,args -p "${left//$'\n'/,}" >&2
        rc=1
    fi
    if ((rc != 0)); then
        for f in "$tmp"/cluster/log/*.log; do
            [[ -e $f ]] && { echo "----- $f" >&2; grep -v pmix "$f" | tail -n 30 >&2; }
        done
    fi
    rm -rf "$tmp"
    ((rc == 0)) && echo "smoke: OK" || echo "smoke: FAILED (exit $rc)" >&2
    exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# wait_until SECONDS WHAT CMD...: retry CMD every 0.1 s for at most SECONDS.
wait_until() {
    local limit=$(($(now) + $1 * 1000)) what=$2
    shift 2
    until "$@"; do
        (($(now) < limit)) || { squeue >&2 || true; fail "$what"; }
        sleep 0.1
    done
}
# gone JOB...: squeue no longer lists the jobs (finished jobs are not listed).
gone() { [[ -z $(squeue -h -j "$(IFS=,; echo "$*")" -o %i 2>/dev/null) ]]; }

t0=$(now)
"$cluster" install
t1=$(now)
"$cluster" start "$tmp/cluster"
t_start=$(($(now) - t1))
# shellcheck source=/dev/null
source "$tmp/cluster/env"

# 1. Trivial array + dependent job.
mkdir "$tmp/a"
t=$(now)
array=$(sbatch --parsable --chdir="$tmp/a" --array=0-3 --cpus-per-task=1 \
    --wrap 'echo $SLURM_ARRAY_TASK_ID > out.$SLURM_ARRAY_TASK_ID')
join=$(sbatch --parsable --chdir="$tmp/a" --dependency="afterok:$array" \
    --wrap 'cat out.0 out.1 out.2 out.3 > all')
wait_until 20 "array $array not done" gone "$array"
t_array=$(($(now) - t))
wait_until 20 "job $join not done" gone "$join"
t_join=$(($(now) - t - t_array))
[[ $(cat "$tmp/a/all") == $'0\n1\n2\n3' ]] || fail "dependent job's output: $(cat "$tmp/a/all")"
echo "smoke: array $array and dependent job $join OK"

# 2. Cancel task 2 of an array mid-run, find it from its missing output, redo it.
mkdir "$tmp/b"
# A task marks its start: a job cancelled while slurmstepd is still launching
# it (~0.1 s) can lose the SIGTERM and run on, so cancel once it has started.
task='id=$SLURM_ARRAY_TASK_ID; touch started.$id; sleep 5; echo $id > out.$id'
t=$(now)
array=$(sbatch --parsable --chdir="$tmp/b" --array=0-3 --cpus-per-task=1 --wrap "$task")
wait_until 20 "task ${array}_2 not started" test -e "$tmp/b/started.2"
scancel "${array}_2"
wait_until 30 "array $array not done" gone "$array"
missing=()
for i in 0 1 2 3; do [[ -s $tmp/b/out.$i ]] || missing+=("$i"); done
[[ ${missing[*]} == 2 ]] || fail "missing outputs: '${missing[*]}' (expected '2')"
redo=$(sbatch --parsable --chdir="$tmp/b" --array="$(IFS=,; echo "${missing[*]}")" \
    --cpus-per-task=1 --wrap "$task")
wait_until 20 "array $redo not done" gone "$redo"
for i in 0 1 2 3; do
    [[ $(cat "$tmp/b/out.$i") == "$i" ]] || fail "out.$i after the resubmission"
done
t_cancel=$(($(now) - t))
echo "smoke: array $array with task 2 cancelled, resubmitted as $redo, OK"

echo "smoke: daemon start-up (node idle, probe ran): $(secs "$t_start")"
echo "smoke: trivial 4-task array, submit->done:    $(secs "$t_array") on $(nproc) CPUs," \
    "i.e. $(secs $((t_array / 4))) per task"
echo "smoke: dependent job after the array:        $(secs "$t_join")"
echo "smoke: cancel + resubmit (sleep 5 tasks):    $(secs "$t_cancel")"
echo "smoke: total (incl. install check):          $(secs $(($(now) - t0)))"
