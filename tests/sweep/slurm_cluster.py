"""A throw-away single-node Slurm cluster for tests: munged with a generated key, slurmctld and slurmd with a
generated slurm.conf, everything (state, spool, logs, sockets) in one temporary folder.

    with SlurmCluster(cpus=2) as cluster:   # raises ClusterUnavailable with the reason when it cannot start
        subprocess.run(["sbatch", ...], env=cluster.env)

Nothing of the machine's own Slurm or munge set-up is read or changed: the daemons get explicit paths and
free ports, and clients find them through SLURM_CONF in cluster.env.
"""

import os
import shutil
import socket
import subprocess
import tempfile
import time


class ClusterUnavailable(Exception):
    """Slurm cannot run here; the message says why (for a skipped test)."""


def _free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _wait(predicate, timeout, what, log=None):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return
        time.sleep(0.2)
    tail = ""
    if log and os.path.exists(log):
        with open(log, errors="replace") as f:
            tail = "; log tail: " + " | ".join(f.read().splitlines()[-5:])
    raise ClusterUnavailable(f"{what} within {timeout} s{tail}")


class SlurmCluster:
    def __init__(self, cpus=2, node_name="ntvnode", partition="ntvtest"):
        self.cpus = cpus
        self.node_name = node_name
        self.partition = partition
        self.dir = None
        self.env = None
        self._daemons = []

    def __enter__(self):
        try:
            self.start()
        except BaseException:
            self.stop()
            raise
        return self

    def __exit__(self, *exc):
        self.stop()

    def start(self):
        for program in ("munged", "mungekey", "slurmctld", "slurmd", "sbatch", "sinfo"):
            if shutil.which(program) is None and not os.path.exists("/usr/sbin/" + program):
                raise ClusterUnavailable(f"{program} is not installed (Debian: munge, slurm-wlm)")
        if os.geteuid() != 0:
            raise ClusterUnavailable("slurmd must run as root to start jobs; this test runs as uid "
                                     f"{os.geteuid()}")
        # Short path: the munge socket path must fit in a sockaddr_un (108 bytes).
        self.dir = tempfile.mkdtemp(prefix="ntvslurm-", dir="/tmp")
        os.chmod(self.dir, 0o755)
        d = self.dir
        for sub in ("state", "spool", "munge"):
            os.makedirs(os.path.join(d, sub))
        os.chmod(os.path.join(d, "munge"), 0o700)
        key = os.path.join(d, "munge", "munge.key")
        self._run(["mungekey", "--create", "--keyfile", key], "mungekey")
        self.munge_socket = os.path.join(d, "munge", "munge.socket")
        self._start_daemon(["munged", "--force", "--key-file", key, "--socket", self.munge_socket,
                            "--pid-file", os.path.join(d, "munge", "munged.pid"),
                            "--log-file", os.path.join(d, "munge", "munged.log"),
                            "--seed-file", os.path.join(d, "munge", "munged.seed")],
                           "munged", pid_file=os.path.join(d, "munge", "munged.pid"))
        _wait(lambda: os.path.exists(self.munge_socket), 10, "munged did not open its socket",
              os.path.join(d, "munge", "munged.log"))

        host = socket.gethostname().split(".")[0]
        conf = os.path.join(d, "slurm.conf")
        with open(conf, "w") as f:
            f.write(f"""ClusterName=ntvtest
SlurmctldHost={host}(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort={_free_port()}
SlurmdPort={_free_port()}
AuthType=auth/munge
AuthInfo=socket={self.munge_socket}
CredType=cred/munge
StateSaveLocation={d}/state
SlurmdSpoolDir={d}/spool
SlurmctldPidFile={d}/slurmctld.pid
SlurmdPidFile={d}/slurmd.pid
SlurmctldLogFile={d}/slurmctld.log
SlurmdLogFile={d}/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
MinJobAge=300
NodeName={self.node_name} NodeHostname={host} NodeAddr=127.0.0.1 CPUs={self.cpus} State=UNKNOWN
PartitionName={self.partition} Nodes={self.node_name} Default=YES MaxTime=INFINITE State=UP
""")
        self.env = dict(os.environ, SLURM_CONF=conf)
        self._start_daemon(["slurmctld", "-i", "-f", conf], "slurmctld",
                           pid_file=os.path.join(d, "slurmctld.pid"))
        self._start_daemon(["slurmd", "-f", conf, "-N", self.node_name], "slurmd",
                           pid_file=os.path.join(d, "slurmd.pid"))
        _wait(self._node_idle, 30, "the node did not become idle", os.path.join(d, "slurmd.log"))

    def _node_idle(self):
        r = subprocess.run(["sinfo", "-h", "-N", "-o", "%t"], env=self.env, capture_output=True, text=True)
        return r.returncode == 0 and r.stdout.strip() in ("idle", "mix", "alloc")

    def _run(self, args, what):
        r = subprocess.run(args, capture_output=True, text=True)
        if r.returncode != 0:
            raise ClusterUnavailable(f"{what} failed: {(r.stderr or r.stdout).strip()}")

    def _start_daemon(self, args, what, pid_file):
        r = subprocess.run(args, capture_output=True, text=True, env=self.env or os.environ)
        if r.returncode != 0:
            raise ClusterUnavailable(f"{what} did not start: {(r.stderr or r.stdout).strip()}")
        _wait(lambda: os.path.exists(pid_file) and os.path.getsize(pid_file) > 0, 15,
              f"{what} wrote no pid file", os.path.join(self.dir, what + ".log"))
        self._daemons.append((what, pid_file))

    def stop(self):
        # Daemons in reverse order; each by the pid it wrote, never by name.
        for what, pid_file in reversed(self._daemons):
            try:
                with open(pid_file) as f:
                    pid = int(f.read().strip())
            except (OSError, ValueError):
                continue
            try:
                os.kill(pid, 15)
            except ProcessLookupError:
                continue
            for _ in range(50):
                try:
                    os.kill(pid, 0)
                except ProcessLookupError:
                    break
                time.sleep(0.1)
            else:
                try:
                    os.kill(pid, 9)
                except ProcessLookupError:
                    pass
        self._daemons = []
        if self.dir and not os.environ.get("NTVARM_KEEP_SLURM_DIR"):
            shutil.rmtree(self.dir, ignore_errors=True)
