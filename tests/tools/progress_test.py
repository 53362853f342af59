#!/usr/bin/env python3
"""`footfall run` for a person watching (issue "Nightly and cluster runs", item 5).

- stderr not a terminal: a plain progress line every --progress-every seconds, no '\\r';
- --log-json: one JSON object per line for each clip, every clip once;
- Ctrl-C (SIGINT): the run stops scheduling clips, exits 130, prints the --incremental
  command that resumes, leaves no corpus files; running that command finishes the corpus
  and gives the files a run without the interruption gives.

    progress_test.py FOOTFALL_EXE PROJECT_DIR WORK_DIR
"""
import json
import os
import shutil
import signal
import subprocess
import sys
import time

exe, project, work = sys.argv[1], sys.argv[2], sys.argv[3]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
config = os.path.join(work, "run.yaml")
with open(config, "w") as f:
    # The bundled clips onto 12 sampled bodies, at one thread: long enough to interrupt.
    f.write("version: 1\n"
            "inputs: {roots: [%s], globs: ['**/*.bvh', '**/*.amc'], formats: [bvh, asf-amc]}\n"
            "normalise: {resample_fps: 30}\n"
            "retarget:\n  targets:\n    - name: body\n      sample: {count: 12, seed: 5}\n"
            "  methods: [limb-vector]\n"
            "outputs: {dir: out, artefacts: [tensor, stats]}\n"
            "run: {max_clips_in_flight: 1}\n" % os.path.join(project, "data"))


def fail(message):
    print("progress_test: " + message)
    sys.exit(1)


def tree(root):
    files = {}
    for r, _, names in os.walk(root):
        for n in names:
            p = os.path.join(r, n)
            files[os.path.relpath(p, root)] = open(p, "rb").read()
    return files


# 1. Progress lines and the clip log.
clean = os.path.join(work, "clean")
log = os.path.join(work, "clips.jsonl")
r = subprocess.run([exe, "run", config, "--out", clean, "--threads", "1", "--progress-every", "0.1",
                    "--log-json", log], stderr=subprocess.PIPE, text=True)
if r.returncode != 0:
    fail("the run exited %d: %s" % (r.returncode, r.stderr))
lines = [l for l in r.stderr.splitlines() if "clips (" in l and "ETA" in l]
if not lines or "\r" in r.stderr:
    fail("no plain progress lines on a non-terminal stderr:\n" + r.stderr)
manifest = json.load(open(os.path.join(clean, "manifest.json")))
ids = sorted(c["id"] for c in manifest["clips"])
events = [json.loads(l) for l in open(log)]
if sorted(e["clip"] for e in events) != ids:
    fail("--log-json lists %s, the manifest %s" % (sorted(e["clip"] for e in events), ids))
for e in events:
    if e["event"] != "clip" or e["status"] != "converted" or e["frames"] <= 0 or e["seconds"] < 0:
        fail("bad clip event %r" % e)
print("progress_test: %d progress lines, %d clip events" % (len(lines), len(events)))

# 2. Ctrl-C after the first clip, then the printed resume command.
out = os.path.join(work, "interrupted")
log2 = os.path.join(work, "interrupted.jsonl")
p = subprocess.Popen([exe, "run", config, "--out", out, "--threads", "1", "--log-json", log2],
                     stderr=subprocess.PIPE, text=True)
deadline = time.time() + 120
while time.time() < deadline and p.poll() is None:
    if os.path.exists(log2) and open(log2).read().count("\n") >= 1:
        break
    time.sleep(0.01)
if p.poll() is not None:
    fail("the run ended before it could be interrupted (exit %d); make the config longer" % p.returncode)
p.send_signal(signal.SIGINT)
_, err = p.communicate(timeout=300)
if p.returncode != 130:
    fail("an interrupted run exited %d, expected 130:\n%s" % (p.returncode, err))
resume = [l.strip() for l in err.splitlines() if l.strip().startswith("footfall run ") and "--incremental" in l]
if len(resume) != 1:
    fail("no resume command printed:\n" + err)
if os.path.exists(os.path.join(out, "manifest.json")):
    fail("an interrupted run wrote manifest.json")
done = open(log2).read().count("\n")
if done >= len(ids):
    fail("every clip finished before the interrupt took effect")
args = resume[0].split()[1:]  # "footfall run ..." -> "run ..."
r = subprocess.run([exe] + args, stderr=subprocess.PIPE, text=True)
if r.returncode != 0:
    fail("the resume command exited %d: %s" % (r.returncode, r.stderr))
a, b = tree(clean), tree(out)
if set(a) != set(b):
    fail("resumed tree differs in files: %s" % sorted(set(a) ^ set(b))[:5])
for rel in sorted(a):
    if rel == "run-log.json":
        continue
    x, y = a[rel], b[rel]
    if rel == "manifest.json":
        x, y = json.loads(x), json.loads(y)
        for m in (x, y):
            m.pop("timings", None)
            m.pop("counts", None)
            for c in m["clips"]:
                if c["status"] == "skipped (up to date)":
                    c["status"] = "converted"
    if rel == "report.md":
        x = b"\n".join(l for l in x.split(b"\n") if not l.startswith(b"Clips: "))
        y = b"\n".join(l for l in y.split(b"\n") if not l.startswith(b"Clips: "))
    if x != y:
        fail("resumed %s differs from an uninterrupted run's" % rel)
print("progress_test: interrupted after %d of %d clips; the resumed tree equals the clean run" % (done, len(ids)))
