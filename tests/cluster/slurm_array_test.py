#!/usr/bin/env python3
"""configs/cluster/slurm-array.sh on a real Slurm: a private single-node cluster from
Debian's slurm-wlm, started here (all state, spool, pid and log files under a temporary
folder, ports of its own, AuthType=auth/none: no munge), runs the script for 4 shards of
the bundled data/ corpus with configs/demo.yaml; the merged tree must equal a single run's,
every file byte for byte but run-log.json (the timings, docs/cluster.md). Teardown cancels
the jobs, waits for the queue to empty and stops the daemons by the PIDs started here.

Exit 0: passed; 1: failed; 77: skipped (slurm-wlm is not installed, or not root: slurmd
needs root), unless FOOTFALL_CI=1 (.ci/run), which makes a skip a failure.

  slurm_array_test.py FOOTFALL_EXE SOURCE_DIR
"""

import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

SKIP = 77
DAEMONS = ("slurmctld", "slurmd")
CLIENTS = ("sbatch", "scontrol", "squeue", "scancel", "sinfo")


def skip(reason):
    if os.environ.get("FOOTFALL_CI") == "1":
        print(f"FAIL: FOOTFALL_CI=1 but {reason} (tools/install-deps.sh installs slurm-wlm)")
        sys.exit(1)
    print(f"SKIP: {reason}")
    sys.exit(SKIP)


def free_ports(n):
    """n TCP ports nothing listens on now (held open together, so they differ)."""
    socks = []
    for _ in range(n):
        s = socket.socket()
        s.bind(("127.0.0.1", 0))
        socks.append(s)
    ports = [s.getsockname()[1] for s in socks]
    for s in socks:
        s.close()
    return ports


def slurm_conf(tmp, host, ctld_port, d_port):
    user = "root"
    return f"""ClusterName=footfalltest
SlurmctldHost={host}(127.0.0.1)
SlurmctldPort={ctld_port}
SlurmdPort={d_port}
SlurmUser={user}
SlurmdUser={user}
AuthType=auth/none
CredType=cred/none
StateSaveLocation={tmp}/state
SlurmdSpoolDir={tmp}/spool
SlurmctldPidFile={tmp}/slurmctld.pid
SlurmdPidFile={tmp}/slurmd.pid
SlurmctldLogFile={tmp}/slurmctld.log
SlurmdLogFile={tmp}/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/builtin
SchedulerParameters=batch_sched_delay=0
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
NodeName={host} NodeAddr=127.0.0.1 CPUs={os.cpu_count() or 1} State=UNKNOWN
PartitionName=footfall Nodes={host} Default=YES MaxTime=INFINITE State=UP
"""


def wait_for(what, predicate, timeout_s, step_s=0.2):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(step_s)
    raise TimeoutError(f"timed out after {timeout_s} s waiting for {what}")


def tree(root):
    """Every regular file under root, relative to it, with its bytes."""
    files = {}
    for folder, _, names in os.walk(root):
        for name in names:
            path = os.path.join(folder, name)
            if os.path.isfile(path) and not os.path.islink(path):
                with open(path, "rb") as f:
                    files[os.path.relpath(path, root)] = f.read()
    return files


def job_state(env, job):
    out = subprocess.run(["scontrol", "-o", "show", "job", job], env=env, capture_output=True, text=True).stdout
    m = re.search(r"JobState=(\S+)", out)
    return m.group(1) if m else ""


def main():
    # A timeout's SIGTERM still tears down (the daemons share this process group, so a kill
    # of the group stops them too).
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(1))
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    footfall, source = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    missing = [p for p in DAEMONS + CLIENTS if shutil.which(p) is None and not os.path.exists(f"/usr/sbin/{p}")]
    if missing:
        skip("slurm-wlm is not installed (no " + ", ".join(missing) + ")")
    if os.geteuid() != 0:
        skip("not root: slurmd runs jobs as their users and needs root")

    t0 = time.monotonic()
    tmp = tempfile.mkdtemp(prefix="footfall-slurm-")
    host = socket.gethostname().split(".")[0]
    ctld_port, d_port = free_ports(2)
    conf = os.path.join(tmp, "slurm.conf")
    for d in ("state", "spool"):
        os.makedirs(os.path.join(tmp, d))
    with open(conf, "w") as f:
        f.write(slurm_conf(tmp, host, ctld_port, d_port))
    env = dict(os.environ, SLURM_CONF=conf)
    for k in list(env):  # a job's own Slurm settings must not leak into this cluster
        if k.startswith(("SLURM_", "SBATCH_", "SQUEUE_")) and k != "SLURM_CONF":
            del env[k]
    daemons = []
    passed = False
    try:
        sbin = lambda p: shutil.which(p) or f"/usr/sbin/{p}"
        with open(os.path.join(tmp, "slurmctld.out"), "w") as log:
            daemons.append(subprocess.Popen([sbin("slurmctld"), "-D", "-i", "-f", conf], env=env, stdout=log,
                                            stderr=subprocess.STDOUT))
        with open(os.path.join(tmp, "slurmd.out"), "w") as log:
            daemons.append(subprocess.Popen([sbin("slurmd"), "-D", "-N", host, "-f", conf], env=env, stdout=log,
                                            stderr=subprocess.STDOUT))

        def node_idle():
            for d in daemons:
                if d.poll() is not None:
                    raise RuntimeError(f"{d.args[0]} exited with {d.returncode}")
            r = subprocess.run(["sinfo", "-h", "-o", "%T"], env=env, capture_output=True, text=True)
            return r.returncode == 0 and r.stdout.strip() == "idle"

        wait_for("the node to be idle", node_idle, 20)
        print(f"cluster up in {time.monotonic() - t0:.1f} s (ports {ctld_port}, {d_port})")

        # First the single run the merge must equal, into the folder the merge then writes (the
        # re-run commands of report.md name it), moved aside.
        config = os.path.join(source, "configs", "demo.yaml")
        out = os.path.join(tmp, "out")
        single = subprocess.run([footfall, "run", config, "--out", out], capture_output=True, text=True)
        if single.returncode != 0:
            raise RuntimeError(f"the single run exited with {single.returncode}: {single.stderr}")
        single_at = os.path.join(tmp, "single")
        os.rename(out, single_at)
        print(f"single run done after {time.monotonic() - t0:.1f} s")

        submit = subprocess.run(["bash", os.path.join(source, "configs", "cluster", "slurm-array.sh"), config, out, "4"],
                                env=dict(env, FOOTFALL=footfall), capture_output=True, text=True)
        print(submit.stdout + submit.stderr, end="")
        if submit.returncode != 0:
            raise RuntimeError(f"slurm-array.sh exited with {submit.returncode}")
        m = re.search(r"array job (\d+).*merge: job (\d+)", submit.stdout)
        if not m:
            raise RuntimeError("slurm-array.sh did not print the job ids")
        array, merge = m.groups()

        final = {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "OUT_OF_MEMORY", "BOOT_FAIL", "DEADLINE"}
        wait_for(f"merge job {merge}", lambda: job_state(env, merge) in final, 60, 0.25)
        state = job_state(env, merge)
        print(f"merge job {merge}: {state} after {time.monotonic() - t0:.1f} s")
        if state != "COMPLETED":
            raise RuntimeError(f"merge job {merge} ended {state}")
        for i in range(4):
            task = job_state(env, f"{array}_{i}")
            if task not in ("COMPLETED", ""):  # "" once Slurm has forgotten it
                raise RuntimeError(f"array task {array}_{i} ended {task}")

        merged, expected = tree(out), tree(single_at)
        if sorted(merged) != sorted(expected):
            raise RuntimeError(f"different files: only merged {sorted(set(merged) - set(expected))}, "
                               f"only single {sorted(set(expected) - set(merged))}")
        differ = []
        for name, data in sorted(expected.items()):
            if name == "run-log.json":
                continue
            if merged[name] != data:
                differ.append(name)
        if differ:
            raise RuntimeError(f"{len(differ)} files differ, e.g. {differ[:5]}")
        print(f"merged tree equals the single run's: {len(expected) - 1} files byte-identical, run-log.json apart")
        passed = True
    except Exception as e:  # noqa: BLE001: every failure is reported with the logs
        print(f"FAIL: {e}")
        for name in ("slurmctld.log", "slurmd.log"):
            path = os.path.join(tmp, name)
            if os.path.exists(path):
                with open(path) as f:
                    print(f"--- {name} (last lines)\n" + "".join(f.readlines()[-15:]))
        for folder, _, names in os.walk(os.path.join(tmp, "out.shards")):
            for name in sorted(n for n in names if n.startswith("slurm-")):
                with open(os.path.join(folder, name)) as f:
                    print(f"--- {name}\n{f.read()}")
    finally:
        teardown(env, daemons)
        if passed:
            shutil.rmtree(tmp, ignore_errors=True)
        else:
            print(f"state kept in {tmp}")
    print(f"{'passed' if passed else 'failed'} in {time.monotonic() - t0:.1f} s")
    return 0 if passed else 1


def teardown(env, daemons):
    """Cancels every job, waits for the queue to empty, stops the daemons started here."""
    if all(d.poll() is None for d in daemons) and daemons:
        subprocess.run(["scancel", "--full", "--user", "root"], env=env, capture_output=True)
        try:
            wait_for("the queue to empty", lambda: subprocess.run(
                ["squeue", "-h"], env=env, capture_output=True, text=True).stdout.strip() == "", 15)
        except TimeoutError as e:
            print(f"teardown: {e}")
    for d in reversed(daemons):  # slurmd first
        if d.poll() is None:
            d.terminate()
        try:
            d.wait(timeout=10)
        except subprocess.TimeoutExpired:
            d.kill()
            d.wait()


if __name__ == "__main__":
    sys.exit(main())
