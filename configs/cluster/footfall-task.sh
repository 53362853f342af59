#!/bin/sh
# The command lines of a sharded Footfall run on a cluster, defined once: what a Slurm array
# task (slurm-array.sh) and a Kubernetes Indexed Job pod (k8s-indexed-job.yaml) run.
#
#   footfall-task.sh shard CONFIG OUT N [footfall run options...]
#       footfall run CONFIG --shard I/N --out OUT.shards/I [options...]
#     I: $SLURM_ARRAY_TASK_ID, else $JOB_COMPLETION_INDEX (Kubernetes), else
#     $FOOTFALL_SHARD_INDEX.
#   footfall-task.sh merge OUT N
#       footfall merge OUT OUT.shards/0 ... OUT.shards/N-1
#
# FOOTFALL names the footfall executable (default: footfall on PATH). With FOOTFALL_DRY_RUN=1
# the command is printed (its words joined by spaces), not run. Exit status: footfall's, except that a shard that
# finished with some clips failed (footfall run's exit 1: its report.md lists them) exits
# 0, so that the merge, which starts only when every shard succeeded, still runs; the
# merge's own exit 1 then says that clips failed (OUT/report.md lists them). Every other
# failure (2: a config or usage error; 3: internal) stops the merge.
set -eu

usage() {
  echo "usage: footfall-task.sh shard CONFIG OUT N [footfall run options...]" >&2
  echo "       footfall-task.sh merge OUT N" >&2
  exit 2
}

# N must be a whole number from 1.
check_count() {
  case "$1" in
    '' | *[!0-9]* | 0*) echo "footfall-task.sh: N must be a whole number from 1, got '$1'" >&2; exit 2 ;;
  esac
}

# With FOOTFALL_DRY_RUN=1: prints the command ("$@") and exits.
print_if_dry_run() {
  if [ "${FOOTFALL_DRY_RUN:-0}" = 1 ]; then
    printf '%s\n' "$*"
    exit 0
  fi
}

footfall=${FOOTFALL:-footfall}

[ $# -ge 1 ] || usage
mode=$1
shift
case "$mode" in
  shard)
    [ $# -ge 3 ] || usage
    config=$1 out=$2 count=$3
    shift 3
    check_count "$count"
    index=${SLURM_ARRAY_TASK_ID:-${JOB_COMPLETION_INDEX:-${FOOTFALL_SHARD_INDEX:-}}}
    if [ -z "$index" ]; then
      echo "footfall-task.sh: no shard index: set SLURM_ARRAY_TASK_ID, JOB_COMPLETION_INDEX or FOOTFALL_SHARD_INDEX" >&2
      exit 2
    fi
    set -- "$footfall" run "$config" --shard "$index/$count" --out "$out.shards/$index" "$@"
    print_if_dry_run "$@"
    # Exit 1 is also a run that could not write its manifest: only a manifest newer than
    # the start of this task says the shard finished (an older one is an earlier run's).
    mkdir -p "$out.shards"
    started="$out.shards/.shard-$index.started"
    : > "$started"
    status=0
    "$@" || status=$?
    if [ "$status" -eq 1 ] && [ -n "$(find "$out.shards/$index/manifest.json" -newer "$started" 2>/dev/null)" ]; then
      status=0
    fi
    rm -f "$started"
    exit "$status"
    ;;
  merge)
    [ $# -eq 2 ] || usage
    out=$1 count=$2
    check_count "$count"
    set -- "$footfall" merge "$out"
    i=0
    while [ "$i" -lt "$count" ]; do
      set -- "$@" "$out.shards/$i"
      i=$((i + 1))
    done
    print_if_dry_run "$@"
    exec "$@"
    ;;
  *) usage ;;
esac
