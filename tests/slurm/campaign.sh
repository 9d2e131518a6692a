#!/usr/bin/env bash
# `srths campaign slurm` on a real one-node Slurm cluster (tests/slurm/cluster.sh):
#   1. a 16-sample campaign of the paper's study as 4 array tasks and a dependent merge job:
#      the merged results.csv is byte for byte the unsharded campaign's;
#   2. a second submission with one task cancelled before it ran: the merge job is cancelled
#      with it (its dependency can no longer be met), `srths campaign status` shows the shard
#      missing, and rerunning `srths campaign slurm --submit` resubmits that shard alone,
#      after which the merge again equals the unsharded file;
#   3. a campaign of an SSP archive written by `srths export-ssp` (the noise-driven study of the
#      master's SSP tests), submitted with --system: the job folder holds the archive (no study
#      file) and the merged results.csv is byte for byte the unsharded `srths campaign --system`;
#   4. the benchmark: a 64-sample campaign unsharded on 2 workers against 4 array tasks of
#      1 CPU each (Slurm's overhead per task), side by side.
# Needs root (it installs slurm-wlm and munge with apt-get if they are missing, and runs the
# daemons). Whatever happens, the cluster is stopped and the temporary folder removed.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
cluster=$here/cluster.sh
srths=${SRTHS_BIN:-$root/target/release/srths}
fmus=${SRTHS_FMU_DIR:-$root/build/fmus}
[[ -x $srths ]] || { echo "campaign.sh: $srths missing (cargo build --release -p srths)" >&2; exit 1; }

tmp=$(mktemp -d)
cleanup() {
    local rc=$?
    trap - EXIT
    "$cluster" stop "$tmp/cluster" || rc=1
    rm -rf "$tmp"
    exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

now() { local t=${EPOCHREALTIME//[.,]/}; echo $((t / 1000)); } # ms
secs() { local m=$1 sign=''; ((m >= 0)) || { sign=-; m=$((-m)); }; printf '%s%d.%03d s' "$sign" $((m / 1000)) $((m % 1000)); }
fail() { echo "campaign.sh: FAIL: $*" >&2; exit 1; }

# Waits (at most $2 s) until job $1 has left the queue.
wait_job() {
    local deadline=$((SECONDS + $2))
    while [[ -n $(squeue -h -j "$1" -o %i 2>/dev/null) ]]; do
        ((SECONDS < deadline)) || fail "job $1 still queued after $2 s"
        sleep 0.2
    done
}

"$cluster" start "$tmp/cluster"
# shellcheck disable=SC1091
source "$tmp/cluster/env"

small=(--samples 16 --duration 2 --tail 0.5)
"$srths" campaign "${small[@]}" --fmu-dir "$fmus" --out "$tmp/whole" --quiet >/dev/null

# 1. A whole submission: array + merge.
out=$("$srths" campaign slurm "${small[@]}" --fmu-dir "$fmus" --tasks 4 --out "$tmp/one" --submit)
echo "$out"
array=$(sed -n 's/.*submitted array job \([0-9]*\).*/\1/p' <<<"$out")
merge=$(sed -n 's/.*and merge job \([0-9]*\).*/\1/p' <<<"$out")
[[ -n $array && -n $merge ]] || fail "no job ids in: $out"
wait_job "$array" 120
wait_job "$merge" 60
cmp "$tmp/whole/results.csv" "$tmp/one/results.csv" || fail "the merged file differs from the unsharded one"
grep -q '"completed": true' "$tmp/one/campaign.json" || fail "campaign.json not completed"
echo "campaign.sh: 4 array tasks merged to the unsharded results.csv, byte for byte"

# 2. One task cancelled before it runs (4 tasks of 1 CPU on this node's CPUs: the last waits
#    for a free CPU unless the node has 4 or more; it is cancelled right after submission
#    either way, before its shard can finish).
out=$("$srths" campaign slurm "${small[@]}" --fmu-dir "$fmus" --tasks 4 --out "$tmp/two" --submit)
array=$(sed -n 's/.*submitted array job \([0-9]*\).*/\1/p' <<<"$out")
merge=$(sed -n 's/.*and merge job \([0-9]*\).*/\1/p' <<<"$out")
scancel "${array}_3"
wait_job "$array" 120
wait_job "$merge" 60
[[ ! -e $tmp/two/results.csv ]] || fail "the merge ran although a task was cancelled"
status=$("$srths" campaign status "$tmp/two")
echo "$status"
grep -Eq '^3/4 +0 +0 +4 ' <<<"$status" || fail "status does not show shard 3/4 missing"
out=$("$srths" campaign slurm "${small[@]}" --fmu-dir "$fmus" --tasks 4 --out "$tmp/two" --submit)
echo "$out"
grep -q "shards 3 of 4" <<<"$out" || fail "the resubmission is not shard 3 alone: $out"
array=$(sed -n 's/.*submitted array job \([0-9]*\).*/\1/p' <<<"$out")
merge=$(sed -n 's/.*and merge job \([0-9]*\).*/\1/p' <<<"$out")
wait_job "$array" 120
wait_job "$merge" 60
cmp "$tmp/whole/results.csv" "$tmp/two/results.csv" || fail "after the resubmission the merge differs"
echo "campaign.sh: a cancelled task was resubmitted alone and the merge equals the unsharded file"

# 3. An SSP system: exported, sharded on Slurm from the copied archive, merged.
"$srths" export-ssp --study "$root/master/tests/data/ssp/noise-driven.toml" --fmu-dir "$fmus" \
    --out "$tmp/noise.ssp" >/dev/null
"$srths" campaign --samples 8 --system "$tmp/noise.ssp" --out "$tmp/ssp-whole" --quiet >/dev/null
out=$("$srths" campaign slurm --samples 8 --system "$tmp/noise.ssp" --tasks 4 --out "$tmp/ssp" --submit)
echo "$out"
array=$(sed -n 's/.*submitted array job \([0-9]*\).*/\1/p' <<<"$out")
merge=$(sed -n 's/.*and merge job \([0-9]*\).*/\1/p' <<<"$out")
[[ -n $array && -n $merge ]] || fail "no job ids in: $out"
grep -q -- "--system $tmp/ssp/slurm/system/noise.ssp" "$tmp/ssp/slurm/campaign.sbatch" \
    || fail "the array job does not run the copied archive"
[[ ! -e $tmp/ssp/slurm/study.toml ]] || fail "a system job copied a study file"
wait_job "$array" 120
wait_job "$merge" 60
cmp "$tmp/ssp-whole/results.csv" "$tmp/ssp/results.csv" || fail "the merged --system campaign differs from the unsharded one"
echo "campaign.sh: a --system campaign as 4 array tasks merged to the unsharded results.csv, byte for byte"

# 4. Benchmark: 64 full runs unsharded on 2 workers vs 4 array tasks of 1 CPU each.
big=(--samples 64)
t0=$(now)
"$srths" campaign "${big[@]}" --fmu-dir "$fmus" --workers 2 --out "$tmp/big-whole" --quiet >/dev/null
t_whole=$(($(now) - t0))
t0=$(now)
out=$("$srths" campaign slurm "${big[@]}" --fmu-dir "$fmus" --tasks 4 --cpus-per-task 1 --out "$tmp/big-slurm" --submit)
array=$(sed -n 's/.*submitted array job \([0-9]*\).*/\1/p' <<<"$out")
merge=$(sed -n 's/.*and merge job \([0-9]*\).*/\1/p' <<<"$out")
wait_job "$array" 300
wait_job "$merge" 60
t_slurm=$(($(now) - t0))
cmp "$tmp/big-whole/results.csv" "$tmp/big-slurm/results.csv" || fail "64-sample merge differs"
per_task=$(((t_slurm - t_whole) / 4))
echo "campaign.sh: benchmark, 64 full runs of the paper's study on $(nproc) CPUs:"
echo "  unsharded, 2 workers               : $(secs "$t_whole")"
echo "  4 Slurm array tasks of 1 CPU + merge: $(secs "$t_slurm") (submit to merged results.csv)"
echo "  Slurm's overhead per task           : $(secs "$per_task") (target < 2 s)"
