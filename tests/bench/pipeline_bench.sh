#!/usr/bin/env bash
# Pipeline benchmark: the ../shared/data corpus (every BVH and AMC) x 16 sampled targets.
# Prints, per configuration, the median wall time of RUNS runs, frames x targets per second,
# peak RSS (from /usr/bin/time -v) and the per-stage thread-seconds of the last run's
# OUT/run-log.json. Never run by CTest.
#
#   bash tests/bench/pipeline_bench.sh [FOOTFALL_EXE] [DATA_DIR] [RUNS]
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
exe="${1:-$root/build/release/tools/footfall}"
data="${2:-$root/../shared/data}"
runs="${3:-3}"
if [ ! -d "$data" ]; then
  echo "pipeline_bench: no corpus at $data (give DATA_DIR)" >&2
  exit 2
fi
cfg="$root/tests/bench/pipeline_bench.yaml"
out="$(mktemp -d /tmp/footfall-bench.XXXXXX)"
trap 'rm -rf "$out"' EXIT

median() { sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }

bench() {  # name, extra args...
  local name="$1"; shift
  local walls=() rss=() cpu=()
  for ((i = 0; i < runs; i++)); do
    rm -rf "$out/run"
    if ! /usr/bin/time -v -o "$out/time.txt" "$exe" run "$cfg" --out "$out/run" "$@" > /dev/null 2> "$out/stderr.txt"; then
      echo "pipeline_bench: '$name' run $((i + 1)) failed:" >&2
      cat "$out/stderr.txt" >&2
      exit 1
    fi
    walls+=("$(/usr/bin/python3 -c "import json;print(json.load(open('$out/run/run-log.json'))['wall_s'])")")
    rss+=("$(awk -F: '/Maximum resident set size/ {gsub(/ /,"",$2); print $2}' "$out/time.txt")")
    cpu+=("$(awk -F: '/Percent of CPU/ {gsub(/[ %]/,"",$2); print $2}' "$out/time.txt")")
  done
  local wall; wall="$(printf '%s\n' "${walls[@]}" | median)"
  local peak; peak="$(printf '%s\n' "${rss[@]}" | median)"
  echo "  CPU share of the process (/usr/bin/time, per run): ${cpu[*]} % (200 % = both cores)"
  /usr/bin/python3 - "$out/run/run-log.json" "$out/run/manifest.json" "$name" "$wall" "$peak" "${walls[*]}" <<'PY'
import json, sys
log = json.load(open(sys.argv[1])); man = json.load(open(sys.argv[2]))
name, wall, peak, walls = sys.argv[3], float(sys.argv[4]), int(sys.argv[5]), sys.argv[6]
tf = log["target_frames"]
print(f"{name}: clips {man['counts']['clips']} (converted {man['counts']['converted']}, failed {man['counts']['failed']}), "
      f"source frames {log['frames']}, frames x targets {tf}")
print(f"  wall median {wall:.2f} s (runs: {walls}), {tf / wall:.0f} frames x targets / s, peak RSS median {peak / 1024:.0f} MiB")
st = log["stage_thread_seconds"]; total = sum(st.values())
print("  stage thread-seconds: " + ", ".join(f"{k} {v:.2f} ({100 * v / total:.0f} %)" for k, v in st.items() if v > 0))
PY
}

echo "machine: $(nproc) hardware threads, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); load: $(cut -d' ' -f1-3 /proc/loadavg)"
if [ "${ONLY_DOUBLED:-0}" != 1 ]; then
  bench "1 thread " --input "$data" --threads 1
  bench "2 threads" --input "$data" --threads 2
fi
# The doubled corpus: a second root, a copy of the corpus under another name, so the copy's
# clips come after the originals (ids data2/...) as a second library would. (A symbolic link
# to the same folder is the same root twice, which the scan refuses.)
cp -r "$data" "$out/data2"
bench "2 threads, corpus doubled" --input "$data" --input "$out/data2" --threads 2
