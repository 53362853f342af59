#!/usr/bin/env python3
"""configs/cluster/k8s-indexed-job.yaml parses as an Indexed Job of N shards and a merge
Job, and its pods run exactly the command lines of the Slurm script: slurm-array.sh prints
what it would submit (FOOTFALL_DRY_RUN=1), and configs/cluster/
footfall-task.sh prints (FOOTFALL_DRY_RUN=1) the footfall command of each shard, with
JOB_COMPLETION_INDEX for the pods and SLURM_ARRAY_TASK_ID for the array tasks, and of the
merge. The two lists must be equal, and name every shard 0 .. N-1 once.

Exit 0: passed; 1: failed; 77: skipped (no PyYAML: python3-yaml), unless FOOTFALL_CI=1.

  k8s_job_test.py SOURCE_DIR
"""

import os
import shlex
import subprocess
import sys

try:
    import yaml
except ImportError:
    if os.environ.get("FOOTFALL_CI") == "1":
        print("FAIL: FOOTFALL_CI=1 but PyYAML is missing (tools/install-deps.sh installs python3-yaml)")
        sys.exit(1)
    print("SKIP: PyYAML is missing (python3-yaml)")
    sys.exit(77)

TASK = os.path.join("configs", "cluster", "footfall-task.sh")

def fail(message):
    print(f"FAIL: {message}")
    sys.exit(1)


def dry_run(source, args, env):
    """The footfall command footfall-task.sh would run with args and env."""
    r = subprocess.run(["sh", os.path.join(source, TASK)] + args, env=dict(os.environ, FOOTFALL_DRY_RUN="1", **env),
                       capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"footfall-task.sh {args}: exit {r.returncode}: {r.stderr}")
    return r.stdout.strip()


def pod_task_args(source, job):
    """The footfall-task.sh arguments of a Job's container; its command must be that script."""
    containers = job["spec"]["template"]["spec"]["containers"]
    if len(containers) != 1:
        fail(f"job {job['metadata']['name']}: {len(containers)} containers, expected 1")
    c = containers[0]
    command = c.get("command", []) + c.get("args", [])
    if command[:1] != ["/bin/sh"] or not command[1].endswith("/" + TASK):
        fail(f"job {job['metadata']['name']} runs {command}, not /bin/sh .../{TASK}")
    env = {e["name"]: e["value"] for e in c.get("env", [])}
    return command[2:], env


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    source = os.path.abspath(sys.argv[1])
    with open(os.path.join(source, "configs", "cluster", "k8s-indexed-job.yaml")) as f:
        docs = [d for d in yaml.safe_load_all(f) if d]
    jobs = {d["metadata"]["labels"]["footfall/stage"]: d for d in docs}
    if [d["kind"] for d in docs] != ["Job", "Job"] or set(jobs) != {"shards", "merge"}:
        fail(f"expected two Jobs labelled footfall/stage shards and merge, got {[(d['kind'], d['metadata']) for d in docs]}")
    for stage, job in jobs.items():
        if job["apiVersion"] != "batch/v1":
            fail(f"{stage}: apiVersion {job['apiVersion']}")
        if job["spec"]["template"]["metadata"]["labels"].get("footfall/stage") != stage:
            fail(f"{stage}: the pod template is not labelled footfall/stage={stage}")
        if job["spec"]["template"]["spec"]["restartPolicy"] != "Never":
            fail(f"{stage}: restartPolicy must be Never (a retried pod is a new pod)")
    shards = jobs["shards"]["spec"]
    if shards.get("completionMode") != "Indexed":
        fail("the shard Job is not an Indexed Job")
    n = shards["completions"]
    shard_args, shard_env = pod_task_args(source, jobs["shards"])
    merge_args, merge_env = pod_task_args(source, jobs["merge"])
    if shard_args[0] != "shard" or len(shard_args) < 4 or shard_args[3] != str(n):
        fail(f"the shard pods run footfall-task.sh {shard_args}, expected shard CONFIG OUT {n} ...")
    if merge_args != ["merge", shard_args[2], str(n)]:
        fail(f"the merge pod runs footfall-task.sh {merge_args}, expected merge {shard_args[2]} {n}")
    if not 1 <= shards.get("parallelism", n) <= n:
        fail(f"parallelism {shards.get('parallelism')} with {n} completions")
    if shard_env.get("FOOTFALL") != merge_env.get("FOOTFALL"):
        fail("the shard and merge pods name different footfall executables")
    footfall = shard_env["FOOTFALL"]

    # The pods' commands, index by index.
    k8s = [dry_run(source, shard_args, {"JOB_COMPLETION_INDEX": str(i), "FOOTFALL": footfall}) for i in range(n)]
    k8s.append(dry_run(source, merge_args, {"FOOTFALL": footfall}))

    # What slurm-array.sh submits for the same config, folder, count and options.
    r = subprocess.run(["bash", os.path.join(source, "configs", "cluster", "slurm-array.sh"), shard_args[1],
                        shard_args[2], str(n)] + shard_args[4:], env=dict(os.environ, FOOTFALL_DRY_RUN="1",
                                                                          FOOTFALL=footfall),
                       capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"slurm-array.sh: exit {r.returncode}: {r.stderr}")
    print(r.stdout, end="")
    calls = [shlex.split(line) for line in r.stdout.splitlines()]
    if [c[:1] for c in calls] != [["sbatch"], ["sbatch"]]:
        fail(f"slurm-array.sh would not run sbatch twice: {r.stdout}")
    calls = [c[1:] for c in calls]
    if len(calls) != 2:
        fail(f"slurm-array.sh called sbatch {len(calls)} times, expected 2")

    def batch_args(call):
        """The batch script's arguments: what follows the script, the first non-option."""
        script = next(i for i, a in enumerate(call) if not a.startswith("-"))
        if not call[script].endswith("/" + TASK):
            fail(f"sbatch submits {call[script]}, not {TASK}")
        return call[:script], call[script + 1:]

    array_options, array_args = batch_args(calls[0])
    merge_options, merge_call_args = batch_args(calls[1])
    if f"--array=0-{n - 1}" not in array_options:
        fail(f"the array is not 0-{n - 1}: {array_options}")
    if "--dependency=afterok:ARRAY_JOB_ID" not in merge_options:
        fail(f"the merge does not wait for the array (afterok): {merge_options}")
    slurm = [dry_run(source, array_args, {"SLURM_ARRAY_TASK_ID": str(i), "FOOTFALL": footfall}) for i in range(n)]
    slurm.append(dry_run(source, merge_call_args, {"FOOTFALL": footfall}))

    if k8s != slurm:
        fail("Kubernetes and Slurm run different commands:\n" +
             "\n".join(f"  k8s:   {a}\n  slurm: {b}" for a, b in zip(k8s, slurm) if a != b))
    shards_named = sorted(shlex.split(c)[shlex.split(c).index("--shard") + 1] for c in k8s[:n])
    if shards_named != sorted(f"{i}/{n}" for i in range(n)):
        fail(f"the shard commands name {shards_named}")
    if k8s[n].split()[:2] != [footfall, "merge"] or len(k8s[n].split()) != 3 + n:
        fail(f"the merge command is {k8s[n]}")
    for c in k8s:
        print(c)
    print(f"passed: {n} shards and the merge, the same command lines on Kubernetes and Slurm")
    return 0


if __name__ == "__main__":
    sys.exit(main())
