#!/usr/bin/env bash
# Pipeline benchmark: `footfall run` over the ../shared/data corpus (every BVH and AMC) x 16
# sampled bodies with limb-vector (tests/bench/pipeline_bench.yaml), the product path.
# Never run by CTest.
#
#   bash tests/bench/pipeline_bench.sh [FOOTFALL_EXE] [DATA_DIR] [RUNS]
#
# For each artefact set (SETS: stats = [stats], tensor = [tensor, stats], all = every
# artefact) and thread count (THREADS), RUNS runs; it prints the median wall time (from
# OUT/run-log.json), frames x targets per second, the median peak RSS (/usr/bin/time -v) and
# the last run's per-stage thread-seconds and rates. With BASELINE_EXE set (an older
# `footfall`, e.g. built from the commit before a change), each run of FOOTFALL_EXE is
# followed by one of the baseline on the same corpus and config, and the ratios of the
# medians are printed: the two are measured side by side, in one session.
# Then, for FOOTFALL_EXE only: the corpus doubled (peak RSS should stay flat), and the
# files per clip of each output layout.
#
# Environment: BASELINE_EXE, SETS (default "stats tensor all"), THREADS (default "1 2"),
# DOUBLED=0 to skip the doubled corpus, LAYOUTS=0 to skip the file counts.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
exe="${1:-$root/build/release/tools/footfall}"
data="${2:-$root/../shared/data}"
runs="${3:-3}"
base="${BASELINE_EXE:-}"
sets="${SETS:-stats tensor all}"
threads="${THREADS:-1 2}"
if [ ! -d "$data" ]; then
  echo "pipeline_bench: no corpus at $data (give DATA_DIR)" >&2
  exit 2
fi
for e in "$exe" ${base:+"$base"}; do
  if [ ! -x "$e" ]; then
    echo "pipeline_bench: no executable at $e" >&2
    exit 2
  fi
done
out="$(mktemp -d /tmp/footfall-bench.XXXXXX)"
trap 'rm -rf "$out"' EXIT
py=/usr/bin/python3

# The bench config with another artefact list (and, for FOOTFALL_EXE only, extra output keys).
make_config() {  # set, extra-outputs-yaml, path
  local list
  case "$1" in
    stats) list="[stats]" ;;
    tensor) list="[tensor, stats]" ;;
    all) list="[tensor, trajectory, bvh, stats]" ;;
    *) echo "pipeline_bench: unknown set '$1'" >&2; exit 2 ;;
  esac
  sed -e "s/^  artefacts: .*/  artefacts: $list$2/" "$root/tests/bench/pipeline_bench.yaml" > "$3"
}

# One run: exe, config, out dir, label, threads, inputs... Appends "wall rss" to $out/<label>.txt.
one_run() {
  local e="$1" cfg="$2" dir="$3" label="$4" t="$5"; shift 5
  local inputs=() root_dir
  for root_dir in "$@"; do inputs+=(--input "$root_dir"); done
  rm -rf "$dir"
  if ! /usr/bin/time -v -o "$out/time.txt" "$e" run "$cfg" --out "$dir" --threads "$t" "${inputs[@]}" \
      > /dev/null 2> "$out/stderr.txt"; then
    echo "pipeline_bench: '$label' failed ($e):" >&2
    cat "$out/stderr.txt" >&2
    exit 1
  fi
  local wall rss
  wall="$("$py" -c "import json,sys;print(json.load(open(sys.argv[1]))['wall_s'])" "$dir/run-log.json")"
  rss="$(awk -F: '/Maximum resident set size/ {gsub(/ /,"",$2); print $2}' "$out/time.txt")"
  echo "$wall $rss" >> "$out/$label.txt"
}

# Median of column $2 of file $1.
median() { awk -v c="$2" '{print $c}' "$1" | sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }

# Prints the measurement of label (its runs, median wall, rate, RSS) and the stage split of dir.
report() {  # label, dir
  "$py" - "$out/$1.txt" "$2/run-log.json" "$2/manifest.json" "$1" <<'PY'
import json, statistics, sys
rows = [tuple(map(float, l.split())) for l in open(sys.argv[1]) if l.strip()]
log = json.load(open(sys.argv[2])); man = json.load(open(sys.argv[3])); label = sys.argv[4]
walls = [r[0] for r in rows]; wall = statistics.median(walls); rss = statistics.median(r[1] for r in rows)
tf = log["target_frames"]
print(f"{label}: clips {man['counts']['clips']} (converted {man['counts']['converted']}, failed {man['counts']['failed']}), "
      f"frames x targets {tf}; wall median {wall:.2f} s (runs {', '.join(f'{w:.2f}' for w in walls)}), "
      f"{tf / wall:.0f} frames x targets / s, peak RSS median {rss / 1024:.0f} MiB")
st = {k: v for k, v in log["stage_thread_seconds"].items() if v > 0}; total = sum(st.values())
print("    stage thread-seconds (last run): " +
      ", ".join(f"{k} {v:.2f} ({100 * v / total:.0f} %, {tf / v / 1000:.0f} k/s)" for k, v in st.items()))
if "tensor_encode" in st:
    # The encoder alone, on the same tensors in the same run, against the run end to end.
    enc = tf / st["tensor_encode"]; e2e = tf / wall / log["threads"]
    print(f"    encoder alone {enc / 1000:.1f} k frames x targets / s per thread; end to end {e2e / 1000:.1f} k "
          f"per thread = {100 * e2e / enc:.0f} % of it (last run's encoder time, median wall)")
PY
}

ratio() {  # baseline label, new label
  "$py" - "$out/$1.txt" "$out/$2.txt" <<'PY'
import statistics, sys
med = lambda p: statistics.median(float(l.split()[0]) for l in open(p) if l.strip())
b, n = med(sys.argv[1]), med(sys.argv[2])
print(f"    => {b / n:.2f}x faster than the baseline (median {b:.2f} s -> {n:.2f} s)")
PY
}

echo "machine: $(nproc) hardware threads, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); load: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "corpus: $data; runs per case: $runs${base:+; baseline: $base}"
for s in $sets; do
  make_config "$s" "" "$out/$s.yaml"
  for t in $threads; do
    for ((i = 0; i < runs; i++)); do
      one_run "$exe" "$out/$s.yaml" "$out/new" "new-$s-$t" "$t" "$data"
      if [ -n "$base" ]; then one_run "$base" "$out/$s.yaml" "$out/base" "base-$s-$t" "$t" "$data"; fi
    done
    report "new-$s-$t" "$out/new"
    if [ -n "$base" ]; then
      report "base-$s-$t" "$out/base"
      ratio "base-$s-$t" "new-$s-$t"
    fi
  done
  case " $threads " in
    *" 1 2 "*)
      "$py" - "$out/new-$s-1.txt" "$out/new-$s-2.txt" "$s" <<'PY'
import statistics, sys
med = lambda p: statistics.median(float(l.split()[0]) for l in open(p) if l.strip())
print(f"  {sys.argv[3]}: 1 -> 2 threads speed-up {med(sys.argv[1]) / med(sys.argv[2]):.2f}x")
PY
      ;;
  esac
done

if [ "${DOUBLED:-1}" != 0 ]; then
  # The doubled corpus: a second root, a copy of the corpus under another name, so the copy's
  # clips come after the originals (ids data2/...) as a second library would. (A symbolic link
  # to the same folder is the same root twice, which the scan refuses.)
  cp -r "$data" "$out/data2"
  make_config all "" "$out/all.yaml"
  for ((i = 0; i < runs; i++)); do
    one_run "$exe" "$out/all.yaml" "$out/single" "single-all-2" 2 "$data"
    one_run "$exe" "$out/all.yaml" "$out/doubled" "doubled-all-2" 2 "$data" "$out/data2"
  done
  report "single-all-2" "$out/single"
  report "doubled-all-2" "$out/doubled"
  "$py" - "$out/single-all-2.txt" "$out/doubled-all-2.txt" <<'PY'
import statistics, sys
rss = lambda p: statistics.median(float(l.split()[1]) for l in open(p) if l.strip())
print(f"  peak RSS, corpus doubled: {rss(sys.argv[1]) / 1024:.0f} -> {rss(sys.argv[2]) / 1024:.0f} MiB "
      f"({100 * (rss(sys.argv[2]) / rss(sys.argv[1]) - 1):+.0f} %)")
PY
  rm -rf "$out/data2"
fi

if [ "${LAYOUTS:-1}" != 0 ]; then
  for layout in per-clip per-item; do
    for s in tensor all; do
      make_config "$s" "\n  layout: $layout" "$out/layout.yaml"
      one_run "$exe" "$out/layout.yaml" "$out/layout" "layout-$layout-$s" 2 "$data"
      "$py" - "$out/layout" "$layout" "$s" <<'PY'
import json, os, sys
root, layout, s = sys.argv[1:4]
man = json.load(open(os.path.join(root, "manifest.json")))
clips = [c for c in man["clips"] if c["status"] == "converted"]
files = sum(len(c["outputs"]) + 1 for c in clips)  # + clip.json
on_disk = sum(len(f) for d, _, f in os.walk(root)) - 4  # minus manifest, summary, report, run-log
print(f"files per clip, {layout}, artefacts {s}: {files / len(clips):.1f} ({files} for {len(clips)} clips; {on_disk} on disk)")
PY
    done
  done
fi
