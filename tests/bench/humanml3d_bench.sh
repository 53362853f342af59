#!/usr/bin/env bash
# The humanml3d artefact's cost: `footfall run` over ../shared/data's CMU BVH, CMU ASF/AMC
# and Bandai Namco clips (every naming with a joint-map preset) x 2 targets, limb-vector, on
# one thread, with artefacts [stats] and [stats, humanml3d], RUNS pairs run side by side.
# Prints per 1,000 retargeted frames (source rate, frames x targets; and per 1,000 of the
# artefact's 20 fps frames, index.csv's): the median of the
# pairs' wall-time difference (what adding the artefact costs end to end: 20 fps joints,
# features, .npy files written, the corpus files) and the median of the run-log's humanml3d
# thread-seconds (computing and encoding, no writing). Never run by CTest.
#
#   bash tests/bench/humanml3d_bench.sh [FOOTFALL_EXE] [DATA_DIR] [RUNS]
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
exe="${1:-$root/build/release/tools/footfall}"
data="${2:-$root/../shared/data}"
runs="${3:-5}"
for d in cmu-bvh cmu-asf-amc bandai-namco; do
  [ -d "$data/$d" ] || { echo "humanml3d_bench: no $data/$d (give DATA_DIR)" >&2; exit 2; }
done
out="$(mktemp -d /tmp/footfall-hml3d-bench.XXXXXX)"
trap 'rm -rf "$out"' EXIT
for set in stats humanml3d; do
  artefacts="[stats]"
  [ "$set" = humanml3d ] && artefacts="[stats, humanml3d]"
  cat > "$out/$set.yaml" <<EOF
version: 1
inputs:
  roots: [$data/cmu-bvh, $data/cmu-asf-amc, $data/bandai-namco]
  files:
    - {match: "**/75_*.bvh", fps: 60}
    - {match: "**/87_*.bvh", fps: 60}
retarget:
  targets:
    - preset: paper-table1
    - preset: uniform-60
  methods: [limb-vector]
outputs:
  dir: $out/out-$set
  artefacts: $artefacts
run:
  threads: 1
EOF
done
for i in $(seq "$runs"); do
  for set in stats humanml3d; do
    rm -rf "$out/out-$set"
    "$exe" run "$out/$set.yaml" > /dev/null 2> "$out/run.err" || { cat "$out/run.err" >&2; exit 1; }
    cp "$out/out-$set/run-log.json" "$out/log-$set-$i.json"
  done
done
/usr/bin/python3 - "$out" "$runs" <<'EOF'
import csv, json, statistics, sys
out, runs = sys.argv[1], int(sys.argv[2])
with open(f"{out}/out-humanml3d/humanml3d/index.csv") as f:
    frames_20 = sum(int(row["frames"]) for row in csv.DictReader(f))
diff, compute, frames = [], [], None
for i in range(1, runs + 1):
    a = json.load(open(f"{out}/log-stats-{i}.json"))
    b = json.load(open(f"{out}/log-humanml3d-{i}.json"))
    frames = b["target_frames"]
    diff.append(b["wall_s"] - a["wall_s"])
    compute.append(b["stage_thread_seconds"]["humanml3d"])
k = 1000.0 / frames
print(f"{frames} retargeted frames ({frames_20} at 20 fps), {runs} pairs, 1 thread")
print(f"wall [stats] median {statistics.median(json.load(open(f'{out}/log-stats-{i}.json'))['wall_s'] for i in range(1, runs + 1)):.3f} s")
print(f"added by humanml3d: {1000 * k * statistics.median(diff):.2f} ms per 1,000 frames end to end "
      f"(pairs: {', '.join(f'{1000 * k * d:.2f}' for d in diff)})")
print(f"humanml3d thread-seconds: {1000 * k * statistics.median(compute):.2f} ms per 1,000 frames")
k20 = 1000.0 / frames_20
print(f"per 1,000 frames at 20 fps: {1000 * k20 * statistics.median(diff):.1f} ms end to end, "
      f"{1000 * k20 * statistics.median(compute):.1f} ms thread-seconds")
EOF
