#!/usr/bin/env bash
# A full disk during `footfall run` (issue "Nightly and cluster runs", item 6): the run on a
# small tmpfs that fills up must
#   - name the file and "No space left on device" for the clips it could not write,
#   - exit 1 (some clips failed), not crash,
#   - leave a manifest.json that parses and agrees with the disk: every file it lists for a
#     converted clip exists with the listed size and sha256, and no temporary file is left,
#   - and, once there is room again, `--incremental` must finish the corpus so that every
#     output file equals a clean run's byte for byte.
# Needs root and tmpfs (mount); exits 77 (CTest: skipped) where it cannot mount one.
#
#   bash tests/tools/full_disk_test.sh FOOTFALL_EXE PROJECT_DIR
set -euo pipefail
exe="$1"
project="$2"
config="$project/configs/demo.yaml"
py=/usr/bin/python3
work="$(mktemp -d /tmp/footfall-full-disk.XXXXXX)"
disk="$work/disk"
mkdir -p "$disk"
cleanup() {
  umount "$disk" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
if [ "$(id -u)" -ne 0 ] || ! mount -t tmpfs -o size=6m tmpfs "$disk" 2>/dev/null; then
  echo "full_disk_test: cannot mount a tmpfs here (needs root); skipped"
  exit 77
fi

# The clean run the recovered tree must equal.
"$exe" run "$config" --out "$work/clean" --threads 2 > /dev/null 2>&1

# 6 MB holds part of the demo's ~30 MB of outputs.
status=0
"$exe" run "$config" --out "$disk/out" --threads 2 > "$work/full.out" 2> "$work/full.err" || status=$?
if [ "$status" -ne 1 ]; then
  echo "full_disk_test: the run on a full disk exited $status, expected 1"; cat "$work/full.err"; exit 1
fi
if ! grep -q "No space left on device" "$work/full.err"; then
  echo "full_disk_test: no 'No space left on device' error"; cat "$work/full.err"; exit 1
fi
if ! grep -Eq "^$disk/out/[^:]+: error: " "$work/full.err"; then
  echo "full_disk_test: errors do not name the file"; cat "$work/full.err"; exit 1
fi

# The manifest agrees with the disk.
"$py" - "$disk/out" <<'EOF'
import hashlib, json, os, sys
out = sys.argv[1]
m = json.load(open(os.path.join(out, "manifest.json")))
statuses = [c["status"] for c in m["clips"]]
assert "failed" in statuses, statuses
listed = set()
for c in m["clips"]:
    if c["status"] != "converted":
        continue
    for o in c["outputs"]:
        p = os.path.join(out, o["path"])
        data = open(p, "rb").read()
        assert len(data) == o["bytes"], p
        assert hashlib.sha256(data).hexdigest() == o["sha256"], p
        listed.add(os.path.normpath(p))
for root, _, files in os.walk(out):
    for f in files:
        assert ".tmp-" not in f, os.path.join(root, f)
print("full_disk_test: manifest consistent; %d converted, %d failed" %
      (statuses.count("converted"), statuses.count("failed")))
EOF

# Room again: the incremental run finishes the corpus.
mount -o remount,size=256m "$disk"
"$exe" run "$config" --out "$disk/out" --threads 2 --incremental > /dev/null 2> "$work/resume.err" || {
  echo "full_disk_test: the incremental run after the full disk failed"; cat "$work/resume.err"; exit 1
}
# Every file equals the clean run's, apart from what describes this run rather than the
# corpus: run-log.json, the counts (manifest and report.md's "Clips:" line) and the status
# of clips the full-disk run had finished (up to date this time), and the timings.
"$py" - "$work/clean" "$disk/out" <<'EOF'
import json, os, sys
a, b = sys.argv[1], sys.argv[2]
def files(root):
    out = set()
    for r, _, fs in os.walk(root):
        for f in fs:
            out.add(os.path.relpath(os.path.join(r, f), root))
    return out
fa, fb = files(a), files(b)
assert fa == fb, ("only in clean:", sorted(fa - fb)[:5], "only in resumed:", sorted(fb - fa)[:5])
for rel in sorted(fa):
    if rel == "run-log.json":
        continue
    da = open(os.path.join(a, rel), "rb").read()
    db = open(os.path.join(b, rel), "rb").read()
    if rel == "manifest.json":
        ja, jb = json.loads(da), json.loads(db)
        for j in (ja, jb):
            j.pop("timings", None)
            j.pop("counts", None)
            for c in j["clips"]:
                if c["status"] == "skipped (up to date)":
                    c["status"] = "converted"
        def where(x, y, path="manifest"):
            if isinstance(x, dict) and isinstance(y, dict):
                for k in sorted(set(x) | set(y)):
                    r = where(x.get(k), y.get(k), path + "." + k)
                    if r: return r
            elif isinstance(x, list) and isinstance(y, list) and len(x) == len(y):
                for i, (u, v) in enumerate(zip(x, y)):
                    r = where(u, v, "%s[%d]" % (path, i))
                    if r: return r
            elif x != y:
                return "%s: %r != %r" % (path, x, y)
            return None
        assert ja == jb, "manifest.json differs beyond timings: " + str(where(ja, jb))
        continue
    if rel == "report.md":  # its "Clips:" line counts this run's conversions
        da = b"\n".join(l for l in da.split(b"\n") if not l.startswith(b"Clips: "))
        db = b"\n".join(l for l in db.split(b"\n") if not l.startswith(b"Clips: "))
    assert da == db, rel
print("full_disk_test: resumed tree equals the clean run (%d files)" % len(fa))
EOF
