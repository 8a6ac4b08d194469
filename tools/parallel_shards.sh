#!/usr/bin/env bash
# Runs a twistbench study as N shards with GNU parallel, on this machine or on several over SSH,
# then merges them into what an unsharded `twistbench batch` writes (docs/cluster.md).
#
#   tools/parallel_shards.sh [--resume] STUDY.yaml N OUT [PARALLEL_OPTION...]
#
# runs, in effect,
#   parallel -j N twistbench batch STUDY --shard {}/N --out OUT/shard_{} -q ::: 0 .. N-1
#   twistbench merge STUDY OUT/shard_0 .. OUT/shard_{N-1} --out OUT/merged
# Options after OUT go to parallel, e.g. `--sshloginfile nodes.txt` to spread the shards over
# the machines listed there (one `[jobs/]host` a line, `:` for this machine); every machine then
# needs twistbench at the same path and the study and OUT on a shared filesystem at the same path.
# --resume continues shards an earlier, interrupted call left (shards without a journal start).
#
# Environment: TWISTBENCH (the binary; default: twistbench on PATH, else build/tools/twistbench),
# PARALLEL_JOBS (shards at once per machine; default N), SHARD_JOBS (workers per shard, -j of
# twistbench batch; default 1).
# Exit code: 0 all runs ok; 1 some runs failed or diverged (recorded; the merge is complete);
# 2 bad usage or input; otherwise the failing shard's or merge's code.
set -euo pipefail

usage() { sed -n '4,5p' "${BASH_SOURCE[0]}" | sed 's/^# *//' >&2; exit 2; }
resume=()
if [ "${1:-}" = "--resume" ]; then resume=(--resume); shift; fi
[ $# -ge 3 ] || usage
study="$1" n="$2" out="$3"
shift 3
[[ "$n" =~ ^[1-9][0-9]*$ ]] || { echo "parallel_shards.sh: N must be a positive integer (got $n)" >&2; exit 2; }
[ -f "$study" ] || { echo "parallel_shards.sh: no study file $study" >&2; exit 2; }
command -v parallel >/dev/null || {
  echo "parallel_shards.sh: GNU parallel is not installed (Debian: apt-get install parallel)" >&2; exit 2; }

if [ -z "${TWISTBENCH:-}" ]; then
  root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
  if command -v twistbench >/dev/null; then TWISTBENCH="$(command -v twistbench)"
  elif [ -x "$root/build/tools/twistbench" ]; then TWISTBENCH="$root/build/tools/twistbench"
  else echo "parallel_shards.sh: no twistbench on PATH and no $root/build/tools/twistbench; set TWISTBENCH" >&2; exit 2
  fi
fi
# absolute paths, so that the commands mean the same on every machine
study="$(cd "$(dirname "$study")" && pwd)/$(basename "$study")"
mkdir -p "$out"
out="$(cd "$out" && pwd)"

# one shard a job; every shard runs even when another fails: a shard whose runs failed or
# diverged (exit 1) is complete, and one that stopped is continued by --resume
status=0
parallel --will-cite --quote -j "${PARALLEL_JOBS:-$n}" \
  --joblog "$out/parallel.joblog" "$@" \
  "$TWISTBENCH" batch "$study" --shard "{}/$n" --out "$out/shard_{}" -j "${SHARD_JOBS:-1}" -q "${resume[@]}" \
  ::: $(seq 0 $((n - 1))) || status=$?
# parallel's exit code is the number of failed jobs; find out whether any was worse than exit 1
worst=0
while read -r _ _ _ _ _ _ code signal _; do
  [[ "$code" =~ ^[0-9]+$ ]] || continue
  if [ "$signal" != 0 ]; then worst=128; elif [ "$code" -gt "$worst" ]; then worst=$code; fi
done < <(tail -n +2 "$out/parallel.joblog")
if [ "$worst" -gt 1 ] || { [ "$status" -ne 0 ] && [ "$worst" -eq 0 ]; }; then
  echo "parallel_shards.sh: a shard did not finish (see $out/parallel.joblog); rerun with --resume" >&2
  exit $(( worst > 1 ? worst : 1 ))
fi

shards=()
for ((i = 0; i < n; i++)); do shards+=("$out/shard_$i"); done
"$TWISTBENCH" merge "$study" "${shards[@]}" --out "$out/merged"
echo "parallel_shards.sh: $n shards merged into $out/merged"
exit "$worst"
