#!/usr/bin/env bash
# Submits a sharded Footfall run to Slurm (docs/cluster.md): a job array of N tasks, task I
# converting shard I/N into OUT.shards/I, then the merge into OUT as a job that starts once
# every task succeeded (--dependency=afterok). Both run configs/cluster/footfall-task.sh,
# the command lines the Kubernetes manifest runs too.
#
#   configs/cluster/slurm-array.sh CONFIG OUT N [footfall run options...]
#
# CONFIG, OUT and FOOTFALL must be paths every node sees (a shared file system). Environment:
#   FOOTFALL        the footfall executable (default: footfall on PATH, else this clone's
#                   build/release/tools/footfall)
#   SBATCH_OPTIONS  more sbatch options for both jobs, e.g. "--partition=cpu --time=2:00:00"
#   SHARD_OPTIONS   more sbatch options for the array only, e.g. "--cpus-per-task=8"
#                   (then pass --threads 8 to footfall run as well)
#   FOOTFALL_DRY_RUN=1  print the two sbatch commands instead of submitting them
# Slurm logs go to OUT.shards/slurm-*.out. Prints the two job ids; the merge's state
# (scontrol show job ID) is the run's: COMPLETED, or FAILED when clips failed (exit 1,
# OUT/report.md lists them) or the shards did not fit together (exit 2).
set -euo pipefail

if [ $# -lt 3 ]; then
  echo "usage: $0 CONFIG OUT N [footfall run options...]" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
config=$(realpath -m -- "$1")
out=$(realpath -m -- "$2")
count=$3
shift 3
case "$count" in
  '' | *[!0-9]* | 0*) echo "$0: N must be a whole number from 1, got '$count'" >&2; exit 2 ;;
esac
if [ -z "${FOOTFALL:-}" ]; then
  FOOTFALL=$(command -v footfall || echo "$here/../../build/release/tools/footfall")
fi
FOOTFALL=$(realpath -m -- "$FOOTFALL")
export FOOTFALL
task="$here/footfall-task.sh"
read -r -a common <<< "${SBATCH_OPTIONS:-}"
read -r -a shard_options <<< "${SHARD_OPTIONS:-}"

array_job=(--parsable --job-name=footfall-shards --array="0-$((count - 1))" --output="$out.shards/slurm-%A_%a.out"
  "${common[@]}" "${shard_options[@]}" "$task" shard "$config" "$out" "$count" "$@")
merge_job=(--parsable --job-name=footfall-merge --kill-on-invalid-dep=yes --output="$out.shards/slurm-merge-%j.out"
  "${common[@]}" "$task" merge "$out" "$count")
if [ "${FOOTFALL_DRY_RUN:-0}" = 1 ]; then
  printf 'sbatch'
  printf ' %q' "${array_job[@]}"
  printf '\nsbatch --dependency=afterok:ARRAY_JOB_ID'
  printf ' %q' "${merge_job[@]}"
  printf '\n'
  exit 0
fi

mkdir -p "$out.shards"
array=$(sbatch "${array_job[@]}")
array=${array%%;*}  # "id;cluster" on a multi-cluster system
merge=$(sbatch --dependency="afterok:$array" "${merge_job[@]}")
merge=${merge%%;*}
echo "footfall: shards: array job $array (tasks 0-$((count - 1)), into $out.shards); merge: job $merge (into $out, after every shard succeeded)"
