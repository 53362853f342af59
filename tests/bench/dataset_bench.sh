#!/usr/bin/env bash
# footfall.torch.MotionDataset's throughput, in windows per second: the bundled data/ clips
# (configs/demo.yaml's inputs and targets, without its resampling, so that augmentation can
# re-read the clips) run once with artefacts [npz, humanml3d]; then, RUNS times each, a fresh
# dataset (nothing cached) read end to end: from the files (humanml3d features, 20 fps
# rows; positions, the clips' rates) and with on-the-fly augmentation (positions: every
# window re-retargeted onto a sampled body), in the main process (a loop over dataset[i])
# and through DataLoader(batch_size=32, num_workers=2), whose workers' start-up is timed
# apart too. Prints medians. Never run by CTest.
#
#   bash tests/bench/dataset_bench.sh [BUILD_DIR] [RUNS]
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="${1:-$root/build/release}"
runs="${2:-5}"
out="$(mktemp -d /tmp/footfall-dataset-bench.XXXXXX)"
trap 'rm -rf "$out"' EXIT
sed -e '/^normalise:/,/resample_fps/d' \
    -e 's#artefacts: \[tensor, trajectory, bvh, stats\]#artefacts: [npz, humanml3d]#' \
    "$root/configs/demo.yaml" > "$out/bench.yaml"
grep -q "artefacts: \[npz, humanml3d\]" "$out/bench.yaml" || { echo "dataset_bench: configs/demo.yaml changed" >&2; exit 2; }
"$build/tools/footfall" run "$out/bench.yaml" --input "$root/data" --out "$out/run" --threads 2 > /dev/null
PYTHONPATH="$build/python" /usr/bin/python3 - "$out/run" "$runs" <<'EOF'
import os, statistics, sys, time
import torch
from footfall.torch import MotionDataset, collate
run, runs = sys.argv[1], int(sys.argv[2])
torch.set_num_threads(1)
cases = [("humanml3d, from files", dict(features="humanml3d", window=64, stride=32)),
         ("positions, from files", dict(features="positions", window=64, stride=32)),
         ("positions, augmented", dict(features="positions", window=64, stride=32, augment={}))]
print(f"load average {os.getloadavg()[0]:.1f}, {runs} runs each, median windows/s (runs)")
for name, kwargs in cases:
    for workers in (0, 2):
        rates = []
        for r in range(runs):
            data = MotionDataset(run, seed=r, **kwargs)
            t0 = time.perf_counter()
            if workers == 0:
                for i in range(len(data)):
                    data[i]
            else:
                for _ in torch.utils.data.DataLoader(data, batch_size=32, num_workers=workers, collate_fn=collate):
                    pass
            rates.append(len(data) / (time.perf_counter() - t0))
        print(f"{name:24s} workers={workers}: {statistics.median(rates):8.0f} windows/s of {len(data)} "
              f"({', '.join(f'{x:.0f}' for x in rates)})")
# What DataLoader(num_workers=2) costs before its first window: two workers started, one window.
startup = []
for r in range(runs):
    data = MotionDataset(run, features="positions", window=64, stride=32)
    t0 = time.perf_counter()
    for _ in torch.utils.data.DataLoader(torch.utils.data.Subset(data, [0]), batch_size=1, num_workers=2):
        pass
    startup.append(time.perf_counter() - t0)
print(f"workers=2 start-up and one window: median {statistics.median(startup):.2f} s "
      f"({', '.join(f'{x:.2f}' for x in startup)})")
EOF
