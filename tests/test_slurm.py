"""`pgnn batch slurm` on a real single-node Slurm cluster.

The test starts its own cluster: Debian's munged, slurmctld and slurmd (scripts/setup.sh
installs slurm-wlm and munge), as child processes of the test (no systemd), with the
munge key and socket, the Slurm configuration, state, spool and logs in a temporary
folder and free ports picked for this run. Every daemon is stopped by its PID at the end,
also when the test fails.

The sweep: 16 sets of the crasher C FMU (y = k t) in 4 array tasks, one of them made to
segfault. Its summary.csv must equal the local unsharded `pgnn batch run`'s (but for the
wall time column); the failed set is named with its task's Slurm state and log file; a
rerun submits only that set.
"""

import csv
import getpass
import os
import secrets
import shutil
import socket
import subprocess
import time
from pathlib import Path

import pytest

from cosim_tools import ROOT, compile_c_fmu

CRASHER = ROOT / "tests" / "plants" / "crasher"
DAEMONS = ["munged", "slurmctld", "slurmd", "sbatch", "scontrol", "sinfo", "squeue"]


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def slurm_conf(d, munge_socket):
    user = getpass.getuser()
    ctld_port, slurmd_port = free_port(), free_port()
    while slurmd_port == ctld_port:
        slurmd_port = free_port()
    for sub in ("state", "spool"):
        (d / sub).mkdir()
    conf = d / "slurm.conf"
    conf.write_text(
        f"""ClusterName=pgnntest
SlurmctldHost=localhost
SlurmctldPort={ctld_port}
SlurmdPort={slurmd_port}
SlurmUser={user}
SlurmdUser={user}
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={munge_socket}
StateSaveLocation={d / "state"}
SlurmdSpoolDir={d / "spool"}
SlurmctldPidFile={d / "slurmctld.pid"}
SlurmdPidFile={d / "slurmd.pid"}
SlurmctldLogFile={d / "slurmctld.log"}
SlurmdLogFile={d / "slurmd.log"}
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc={d / "jobcomp.txt"}
MailProg=/bin/true
ReturnToService=2
MpiDefault=none
NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
"""
    )
    return conf


def stop(procs):
    """Stops the daemons by PID, the last started first."""
    for p in reversed(procs):
        if p.poll() is None:
            p.terminate()
            try:
                p.wait(timeout=15)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """The environment (SLURM_CONF) of a running single-node cluster."""
    missing = [c for c in DAEMONS if shutil.which(c) is None]
    assert not missing, f"{missing} not found: scripts/setup.sh installs slurm-wlm and munge"
    d = tmp_path_factory.mktemp("slurm")
    key = d / "munge.key"
    key.write_bytes(secrets.token_bytes(1024))
    key.chmod(0o400)
    munge_socket = d / "munge.socket"
    procs = []
    try:
        logs = open(d / "daemons.out", "w")
        procs.append(
            subprocess.Popen(
                ["munged", "-F", "--force", f"--key-file={key}", f"--socket={munge_socket}",
                 f"--pid-file={d / 'munged.pid'}", f"--log-file={d / 'munged.log'}",
                 f"--seed-file={d / 'munged.seed'}"],
                stdout=logs, stderr=subprocess.STDOUT,
            )
        )
        deadline = time.monotonic() + 20
        while not munge_socket.exists():
            assert procs[0].poll() is None, (d / "munged.log").read_text()
            assert time.monotonic() < deadline, "munged did not open its socket"
            time.sleep(0.1)
        conf = slurm_conf(d, munge_socket)
        env = {**os.environ, "SLURM_CONF": str(conf)}
        procs.append(subprocess.Popen(["slurmctld", "-D", "-f", str(conf)], env=env, stdout=logs, stderr=subprocess.STDOUT))
        procs.append(subprocess.Popen(["slurmd", "-D", "-f", str(conf), "-N", "localhost"], env=env, stdout=logs, stderr=subprocess.STDOUT))
        deadline = time.monotonic() + 60
        while True:
            state = subprocess.run(["sinfo", "-h", "-o", "%T"], env=env, capture_output=True, text=True).stdout.strip()
            if state == "idle":
                break
            for p in procs:
                assert p.poll() is None, f"a daemon ended: {(d / 'daemons.out').read_text()}"
            assert time.monotonic() < deadline, f"the node is {state!r}, not idle"
            time.sleep(0.5)
        yield env
    finally:
        stop(procs)


def summary_without_wall_time(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0][-1] == "wall_time_s"
    return [r[:-1] for r in rows]


def test_a_sweep_as_a_job_array_equals_the_local_run_and_reruns_only_the_failed_set(cluster, pgnn, tmp_path):
    fmu = compile_c_fmu(CRASHER / "crasher.c", CRASHER / "modelDescription.xml", tmp_path, "Crasher")
    sets = tmp_path / "sets.csv"
    rows = ["name,k,crash_mode,crash_at"] + [f"p{i:02},{0.5 + 0.25 * i},{1 if i == 7 else 0},0.5" for i in range(16)]
    sets.write_text("\n".join(rows) + "\n")
    common = [str(fmu), "--sets", str(sets), "--step", "0.01",
              "--summary", "y:final,mean,rms", "--timeout", "60"]
    slurm = [str(pgnn), "batch", "slurm"] + common + ["--partition", "debug", "--sets-per-task", "4",
                                                      "--time", "00:05:00", "--max-parallel", "2"]

    local = subprocess.run([str(pgnn), "batch", "run"] + common + ["--out-dir", str(tmp_path / "local")],
                           capture_output=True, text=True)
    assert local.returncode == 1, local.stderr
    assert "p07: error: crashed: killed by SIGSEGV" in local.stderr

    out = tmp_path / "cluster"
    dry = subprocess.run(slurm + ["--out-dir", str(out), "--dry-run"], env=cluster, capture_output=True, text=True)
    assert dry.returncode == 0, dry.stderr
    assert "#SBATCH --array=1-4%2\n" in dry.stdout and "#SBATCH --partition=debug\n" in dry.stdout
    assert 'batch task --shard "${SLURM_ARRAY_TASK_ID}/4" --resume' in dry.stdout
    # The tasks get the parsed options (JSON in the script), none of the Slurm ones.
    assert '"summary":["y:final,mean,rms"]' in dry.stdout and '"partition"' not in dry.stdout
    assert not out.exists(), "a dry run writes nothing"

    first = subprocess.run(slurm + ["--out-dir", str(out)], env=cluster, capture_output=True, text=True, timeout=300)
    assert first.returncode == 1, first.stdout + first.stderr
    assert "4 array tasks for 16 sets" in first.stdout, first.stdout
    assert summary_without_wall_time(out / "summary.csv") == summary_without_wall_time(tmp_path / "local" / "summary.csv")
    job = first.stdout.split("submitted job ")[1].split(":")[0]
    with open(out / "slurm" / f"tasks-{job}.csv", newline="") as f:
        tasks = list(csv.DictReader(f))
    assert sorted(int(t["task"]) for t in tasks) == [1, 2, 3, 4]
    failed = [t for t in tasks if t["state"] != "COMPLETED"]
    assert [t["state"] for t in failed] == ["FAILED"], tasks
    log = Path(failed[0]["log"])
    assert log == out / "slurm" / f"task-{failed[0]['task']}.log"
    assert f"array task {failed[0]['task']}: FAILED, log {log}" in first.stderr, first.stderr
    assert "p07: crashed: killed by SIGSEGV (signal 11)" in first.stderr
    assert "p07: error: crashed: killed by SIGSEGV" in log.read_text()
    assert (out / "p07.csv.partial").read_text().startswith("time,y,steps\n")

    # The rerun submits one task for the one set without a result; the others' results
    # are not touched.
    results = out / "summaries"
    before = {p.name: p.stat().st_mtime_ns for p in results.glob("*.json") if p.name != "p07.json"}
    second = subprocess.run(slurm + ["--out-dir", str(out)], env=cluster, capture_output=True, text=True, timeout=300)
    assert second.returncode == 1, second.stdout + second.stderr
    assert "1 array tasks for 1 sets (1 of 16 without a result)" in second.stdout, second.stdout
    job2 = second.stdout.split("submitted job ")[1].split(":")[0]
    with open(out / "slurm" / f"tasks-{job2}.csv", newline="") as f:
        assert [t["task"] for t in csv.DictReader(f)] == ["1"]
    assert {p.name: p.stat().st_mtime_ns for p in results.glob("*.json") if p.name != "p07.json"} == before
    assert summary_without_wall_time(out / "summary.csv") == summary_without_wall_time(tmp_path / "local" / "summary.csv")

    # --no-wait returns once submitted; `batch gather` then gives the same table from what
    # the arrays left.
    (out / "summary.csv").unlink()
    third = subprocess.run(slurm + ["--out-dir", str(out), "--no-wait"], env=cluster, capture_output=True, text=True, timeout=60)
    assert third.returncode == 0, third.stdout + third.stderr
    assert f"when it is done: pgnn batch gather {out}" in third.stdout
    job3 = third.stdout.split("submitted job ")[1].split(":")[0]
    deadline = time.monotonic() + 120
    while subprocess.run(["squeue", "-h", "-j", job3], env=cluster, capture_output=True, text=True).stdout.strip():
        assert time.monotonic() < deadline, "the --no-wait job did not end"
        time.sleep(0.5)
    gathered = subprocess.run([str(pgnn), "batch", "gather", str(out)], capture_output=True, text=True)
    assert gathered.returncode == 1 and "16 sets (1 not ok)" in gathered.stdout, gathered.stdout + gathered.stderr
    assert summary_without_wall_time(out / "summary.csv") == summary_without_wall_time(tmp_path / "local" / "summary.csv")
