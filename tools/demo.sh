#!/usr/bin/env bash
# The README's demo: installs the Debian packages, builds the release preset and converts
# the bundled data/ samples with configs/demo.yaml into out/demo/ (manifest.json,
# summary.csv, report.md, run-log.json, and per clip motion.exr, trajectory.exr and stats.json
# holding every target x method, with the BVH files under <clip>/<target>/<method>/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
jobs=$(nproc 2>/dev/null || echo 2)
cmake --preset release
cmake --build --preset release -j "$jobs" --target footfall
start=$(date +%s.%N)
status=0
build/release/tools/footfall run configs/demo.yaml --out out/demo || status=$?
end=$(date +%s.%N)
echo "demo: footfall run took $(awk "BEGIN{printf \"%.1f\", $end - $start}") s (exit $status); see out/demo/report.md"
exit $status
