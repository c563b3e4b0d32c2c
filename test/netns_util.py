"""Network-namespace helpers for the tests that put DDS on a real interface (test_netns.py).
Size: :class:`VethPair` and its subclass :class:`DelayLink` share the namespace lifecycle and
the capability probes that decide whether the tests can run.

:class:`VethPair` creates two namespaces joined by a veth pair, each end with an address in a
private /24 (``10.203.<n>.1`` and ``.2``), loopback up and a multicast route on the veth (Fast DDS
discovery uses multicast 239.255.0.1), and deletes both namespaces on exit, also when the test
fails.  Deleting a namespace deletes its veth end, and the peer with it.  Processes still running
inside a namespace at teardown were started by the test (nothing else runs in a namespace it just
created) and are killed first.

Names are unique per test run: ``fsn<pid>x<k>a`` / ``...b`` (namespaces), ``fv<pid>x<k>a`` (veth;
Linux limits interface names to 15 characters).  :func:`cleanup_stale` removes namespaces of
earlier runs whose pytest process is gone (a run killed with -9 cannot clean up after itself).

Impairment: the kernel of the development machine has no queueing disciplines (``tc qdisc add ...
netem`` answers "Specified qdisc kind is unknown"), so netem delay cannot be applied;
:func:`netem_status` probes for it and returns the exact reason.  Random packet loss is applied in
the kernel with netfilter instead (``iptables -m statistic --mode random --probability p -j DROP``
on the veth), which drops real packets on the real interface: :meth:`VethPair.add_loss`.  Delay:
:class:`DelayLink` joins the two namespaces by two TUN devices and the user-space forwarder
``tools/delay_link.py`` (fixed delay, seeded random loss, both directions) instead of a veth pair.
On a kernel with netem, ``tc qdisc add dev <veth> root netem delay 5ms loss 1%`` on a
:class:`VethPair` does the same.
"""

import itertools
import json
import os
import shutil
import signal
import subprocess
import sys
import time

IP = shutil.which("ip") or "/usr/sbin/ip"
_counter = itertools.count()
PREFIX = "fsn"


def _run(*argv, check=True, timeout=20):
    out = subprocess.run(list(argv), capture_output=True, text=True, timeout=timeout)
    if check and out.returncode != 0:
        raise RuntimeError(f"{' '.join(argv)} failed ({out.returncode}): {out.stderr.strip()}")
    return out


def netns_status():
    """(True, '') when this process may create network namespaces and veth pairs, else (False,
    reason)."""
    if not hasattr(os, "geteuid") or os.geteuid() != 0:
        return (
            False,
            "network namespaces need root (CAP_SYS_ADMIN + CAP_NET_ADMIN); this test runs as a "
            "user",
        )
    if not os.path.exists(IP):
        return False, "the iproute2 'ip' command is not installed"
    name = f"{PREFIX}{os.getpid()}probe"
    out = _run(IP, "netns", "add", name, check=False)
    if out.returncode != 0:
        return False, f"'ip netns add' refused: {out.stderr.strip()}"
    try:
        veth = f"fv{os.getpid() % 100000}p"
        out = _run(
            IP,
            "-n",
            name,
            "link",
            "add",
            veth + "a",
            "type",
            "veth",
            "peer",
            "name",
            veth + "b",
            check=False,
        )
        if out.returncode != 0:
            return False, f"veth pairs are not available: {out.stderr.strip()}"
    finally:
        _run(IP, "netns", "del", name, check=False)
    return True, ""


def cleanup_stale():
    """Delete namespaces named ``fsn<pid>...`` whose creating process no longer exists."""
    out = _run(IP, "netns", "list", check=False)
    for line in out.stdout.splitlines():
        name = line.split()[0] if line.split() else ""
        if not name.startswith(PREFIX):
            continue
        digits = "".join(itertools.takewhile(str.isdigit, name[len(PREFIX) :]))
        if digits and not os.path.exists(f"/proc/{digits}"):
            _kill_inside(name)
            _run(IP, "netns", "del", name, check=False)


def _kill_inside(ns):
    out = _run(IP, "netns", "pids", ns, check=False)
    for pid in out.stdout.split():
        try:
            os.kill(int(pid), signal.SIGKILL)
        except (ProcessLookupError, ValueError):
            pass


def netem_status(ns, dev):
    """Try ``tc qdisc add dev <dev> root netem delay 5ms loss 1%`` in ``ns``: (True, '') or (False,
    reason)."""
    tc = shutil.which("tc")
    if tc is None:
        return False, "tc (iproute2) is not installed"
    out = _run(
        IP,
        "netns",
        "exec",
        ns,
        tc,
        "qdisc",
        "add",
        "dev",
        dev,
        "root",
        "netem",
        "delay",
        "5ms",
        "loss",
        "1%",
        check=False,
    )
    if out.returncode == 0:
        _run(IP, "netns", "exec", ns, tc, "qdisc", "del", "dev", dev, "root", check=False)
        return True, ""
    return False, (
        f"'tc qdisc add dev {dev} root netem delay 5ms loss 1%' failed: {out.stderr.strip()} "
        "(this kernel has no queueing disciplines: no sch_netem, no modules to load)"
    )


def iptables_status():
    """(True, '') when netfilter random-drop rules can be installed, else (False, reason)."""
    if shutil.which("iptables") is None:
        return False, "iptables is not installed (apt-get install iptables)"
    return True, ""


class VethPair:
    """Two fresh namespaces ``a`` and ``b`` joined by a veth pair; a context manager.

    ``multicast=False`` drops every multicast packet leaving the veth (netfilter, needs iptables):
    the namespaces then behave like hosts on a network that does not carry multicast (some Wi-Fi,
    cloud VPCs), where only static peers can discover each other.  (Removing the multicast route
    instead is not the same: Fast DDS then fails to discover even its static peers.)

    Attributes
    ----------
    ns : dict  side ('a' | 'b') -> namespace name
    dev : dict side -> interface name inside that namespace
    addr : dict side -> IPv4 address (no prefix length)
    """

    def __init__(self, multicast=True):
        self.multicast = multicast
        k = next(_counter)
        pid = os.getpid()
        tag = f"{pid % 100000}x{k}"
        self.ns = {"a": f"{PREFIX}{pid}x{k}a", "b": f"{PREFIX}{pid}x{k}b"}
        self.dev = {"a": f"fv{tag}a", "b": f"fv{tag}b"}
        subnet = 1 + (pid * 5 + k) % 250
        self.addr = {"a": f"10.203.{subnet}.1", "b": f"10.203.{subnet}.2"}
        self._procs = []
        self._up = False

    # -------------------------------------------------------------- lifecycle
    def __enter__(self):
        try:
            for side in "ab":
                _run(IP, "netns", "add", self.ns[side])
            _run(
                IP,
                "link",
                "add",
                self.dev["a"],
                "netns",
                self.ns["a"],
                "type",
                "veth",
                "peer",
                "name",
                self.dev["b"],
                "netns",
                self.ns["b"],
            )
            for side in "ab":
                n = self.ns[side]
                _run(IP, "-n", n, "link", "set", "lo", "up")
                _run(IP, "-n", n, "addr", "add", f"{self.addr[side]}/24", "dev", self.dev[side])
                _run(IP, "-n", n, "link", "set", self.dev[side], "up")
                _run(IP, "-n", n, "route", "add", "224.0.0.0/4", "dev", self.dev[side])
                if not self.multicast:
                    _run(
                        IP,
                        "netns",
                        "exec",
                        n,
                        "iptables",
                        "-A",
                        "OUTPUT",
                        "-o",
                        self.dev[side],
                        "-d",
                        "224.0.0.0/4",
                        "-j",
                        "DROP",
                    )
            self._up = True
            return self
        except BaseException:
            self.close()
            raise

    def __exit__(self, *exc):
        self.close()
        return False

    def close(self):
        """Stop every process started here, kill whatever still runs inside, delete both
        namespaces."""
        for p in self._procs:
            if p.poll() is None:
                p.kill()
        for p in self._procs:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                pass
        for side in "ab":
            _kill_inside(self.ns[side])
            _run(IP, "netns", "del", self.ns[side], check=False)
        self._up = False

    def exists(self):
        names = _run(IP, "netns", "list", check=False).stdout
        return any(self.ns[s] in names for s in "ab")

    # -------------------------------------------------------------- processes and counters
    def popen(self, side, argv, env, **kwargs):
        """Start ``argv`` inside namespace ``side``; stdout/stderr default to pipes (text)."""
        kwargs.setdefault("stdout", subprocess.PIPE)
        kwargs.setdefault("stderr", subprocess.PIPE)
        kwargs.setdefault("text", True)
        p = subprocess.Popen([IP, "netns", "exec", self.ns[side], *argv], env=env, **kwargs)
        self._procs.append(p)
        return p

    def counters(self, side):
        """{'tx_bytes', 'rx_bytes', 'tx_packets', 'rx_packets'} of the veth end in ``side``."""
        out = {}
        for key in ("tx_bytes", "rx_bytes", "tx_packets", "rx_packets"):
            r = _run(
                IP,
                "netns",
                "exec",
                self.ns[side],
                "cat",
                f"/sys/class/net/{self.dev[side]}/statistics/{key}",
            )
            out[key] = int(r.stdout.strip())
        return out

    def add_loss(self, side, probability):
        """Drop outgoing packets on the veth of ``side`` at random with ``probability`` (netfilter,
        in-kernel)."""
        if not 0.0 <= probability <= 1.0:
            raise ValueError(f"probability must be in [0, 1], got {probability}")
        _run(
            IP,
            "netns",
            "exec",
            self.ns[side],
            "iptables",
            "-A",
            "OUTPUT",
            "-o",
            self.dev[side],
            "-m",
            "statistic",
            "--mode",
            "random",
            "--probability",
            f"{probability:g}",
            "-j",
            "DROP",
        )

    def dropped(self, side):
        """Packets dropped so far by :meth:`add_loss` rules of ``side``."""
        r = _run(IP, "netns", "exec", self.ns[side], "iptables", "-L", "OUTPUT", "-v", "-n", "-x")
        total = 0
        for line in r.stdout.splitlines():
            parts = line.split()
            if len(parts) > 2 and parts[2] == "DROP":
                total += int(parts[0])
        return total


#: Fast DDS profile for lossy links (docs/NETWORK.md): a reliable writer announces its samples
#: every 10 ms (heartbeat) instead of the default 3 s, and NACKs are answered at once, so a lost
#: sample is repaired within about one heartbeat instead of stalling a lockstep loop for seconds.
#: ROS QoS (reliability, depth) still come from the node; only these timing attributes come from
#: the file.
FASTDDS_LOSSY_LINK_XML = """<?xml version="1.0" encoding="UTF-8" ?>
<profiles xmlns="http://www.eprosima.com/XMLSchemaProfiles">
  <data_writer profile_name="flight_stack_writer" is_default_profile="true">
    <times>
      <heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod>
      <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
    </times>
  </data_writer>
  <data_reader profile_name="flight_stack_reader" is_default_profile="true">
    <times>
      <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
    </times>
  </data_reader>
</profiles>
"""


def dds_env(base_env, domain_id):
    """Environment for a node inside a namespace: DDS over UDPv4 only, subnet discovery, and the
    project's opt-in to other hosts (``FLIGHT_STACK_DDS_NETWORK=1``).

    ``FASTDDS_BUILTIN_TRANSPORTS=UDPv4`` disables Fast DDS's shared-memory transport: both
    namespaces share /dev/shm, and Fast DDS would otherwise move the samples through shared memory,
    not the veth.
    """
    env = dict(base_env)
    env["ROS_DOMAIN_ID"] = str(domain_id)
    # the project's executables keep to loopback unless told otherwise (flight_ros/dds_profile.py)
    env["FLIGHT_STACK_DDS_NETWORK"] = "1"
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "SUBNET"
    env["FASTDDS_BUILTIN_TRANSPORTS"] = "UDPv4"
    env.pop("ROS_LOCALHOST_ONLY", None)
    env.pop("ROS_STATIC_PEERS", None)
    return env


def udp_bindings(pid):
    """``[(local IPv4 address, port)]`` of the UDP sockets process ``pid`` holds, from
    ``/proc/<pid>/fd`` (socket inodes) and ``/proc/<pid>/net/udp`` (the table of the process's own
    network namespace; addresses little-endian hex, as the kernel prints them).  IPv6 sockets
    (``net/udp6``) are listed as ``("::", port)`` whatever their address: Fast DDS opens none
    here, and any would be a finding."""
    inodes = set()
    try:
        for fd in os.listdir(f"/proc/{pid}/fd"):
            try:
                link = os.readlink(f"/proc/{pid}/fd/{fd}")
            except OSError:
                continue  # closed meanwhile
            if link.startswith("socket:["):
                inodes.add(link[len("socket:[") : -1])
    except OSError:
        return []
    out = []
    for table in ("udp", "udp6"):
        try:
            with open(f"/proc/{pid}/net/{table}") as f:
                lines = f.read().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            cols = line.split()
            if len(cols) < 10 or cols[9] not in inodes:
                continue
            addr_hex, port_hex = cols[1].split(":")
            port = int(port_hex, 16)
            if table == "udp":
                octets = bytes.fromhex(addr_hex)[::-1]
                out.append((".".join(str(b) for b in octets), port))
            else:
                out.append(("::", port))
    return sorted(out)


def wait_for_line(proc, needle, timeout_s):
    """Read ``proc.stdout`` until a line contains ``needle``; return the line (None on timeout /
    exit)."""
    import selectors

    sel = selectors.DefaultSelector()
    sel.register(proc.stdout, selectors.EVENT_READ)
    end = time.monotonic() + timeout_s
    try:
        while time.monotonic() < end:
            if not sel.select(timeout=max(0.0, end - time.monotonic())):
                continue
            line = proc.stdout.readline()
            if not line:
                return None
            if needle in line:
                return line
    finally:
        sel.close()
    return None


# -------------------------------------------------------------------- delay: user-space delay line
#: The forwarder (tools/delay_link.py) that replaces netem delay on this kernel.
DELAY_LINK_TOOL = os.path.join(
    os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "tools", "delay_link.py"
)


def tun_status():
    """(True, '') when this process may create TUN devices (root, /dev/net/tun, TUNSETIFF), else
    (False, reason)."""
    ok, reason = netns_status()
    if not ok:
        return ok, reason
    import fcntl
    import struct

    try:
        fd = os.open("/dev/net/tun", os.O_RDWR)
    except OSError as e:
        return False, f"/dev/net/tun cannot be opened ({e}): no TUN devices for the delay link"
    try:
        name = f"fdl{os.getpid() % 100000}p"
        fcntl.ioctl(
            fd, 0x400454CA, struct.pack("16sH", name.encode(), 0x0001 | 0x1000)
        )  # TUNSETIFF, TUN|NO_PI
    except OSError as e:
        return False, f"TUNSETIFF on /dev/net/tun refused ({e}): no TUN devices for the delay link"
    finally:
        os.close(fd)  # a non-persistent tun disappears with its fd
    return True, ""


def _die_with_parent():
    """preexec_fn: the child gets SIGTERM when the test process dies (prctl PR_SET_PDEATHSIG), even
    by -9."""
    import ctypes

    ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGTERM, 0, 0, 0)  # PR_SET_PDEATHSIG = 1


class DelayLink(VethPair):
    """Two fresh namespaces joined by the user-space delay line of tools/delay_link.py; a context
    manager.

    The same interface as :class:`VethPair` (``ns``, ``dev``, ``addr``, ``popen``, ``counters``,
    ``exists``), but the link is a pair of TUN devices (``fdl<pid>x<k>a`` / ``...b``,
    ``10.204.<n>.1`` / ``.2``) whose packets a forwarder process in the root namespace holds for
    ``delay_ms`` each way and drops with probability ``loss`` (seeded), because this kernel has no
    netem (:func:`netem_status`).  On exit (also when the body fails) the processes started with
    :meth:`popen` are stopped, the forwarder gets SIGTERM (its ``SUMMARY`` is kept in
    :attr:`summary`; the tun devices vanish with it) and both namespaces are deleted.  The
    forwarder also receives SIGTERM if the test process dies (PR_SET_PDEATHSIG);
    :func:`cleanup_stale` removes the namespaces of such a run.

    Parameters
    ----------
    delay_ms : float  one-way delay [ms], both directions
    loss : float      drop probability per packet, each direction, in [0, 1]
    jitter_ms : float uniform jitter half-width [ms] (0: fixed delay)
    seed : int        seed of the forwarder's loss/jitter RNG
    rt_priority : int the forwarder runs SCHED_FIFO at this priority (0: normal scheduling).
                      netem runs in the kernel; a normal-priority forwarder on the shared 2-core
                      machine was once woken hundreds of ms late (hold p99 347 ms) while other
                      suites kept both cores busy.  The loop sleeps in select between packets, so
                      it takes little CPU.
    """

    def __init__(self, delay_ms=5.0, loss=0.0, jitter_ms=0.0, seed=1, rt_priority=10):
        super().__init__()
        self.rt_priority = rt_priority
        if delay_ms < 0 or jitter_ms < 0 or not 0.0 <= loss <= 1.0:
            raise ValueError(
                f"DelayLink: delay_ms={delay_ms} and jitter_ms={jitter_ms} must be >= 0, "
                f"loss={loss} in [0, 1]"
            )
        self.delay_ms, self.loss, self.jitter_ms, self.seed = delay_ms, loss, jitter_ms, seed
        tag = self.dev["a"][2:-1]  # '<pid%100000>x<k>' as VethPair chose it
        self.dev = {"a": f"fdl{tag}a", "b": f"fdl{tag}b"}
        self.subnet = int(self.addr["a"].split(".")[2])
        self.addr = {"a": f"10.204.{self.subnet}.1", "b": f"10.204.{self.subnet}.2"}
        self.forwarder = None
        self.summary = None

    def __enter__(self):
        try:
            for side in "ab":
                _run(IP, "netns", "add", self.ns[side])
            self.forwarder = subprocess.Popen(
                [
                    sys.executable,
                    DELAY_LINK_TOOL,
                    "--ns-a",
                    self.ns["a"],
                    "--ns-b",
                    self.ns["b"],
                    "--dev-a",
                    self.dev["a"],
                    "--dev-b",
                    self.dev["b"],
                    "--subnet",
                    str(self.subnet),
                    "--delay-ms",
                    f"{self.delay_ms:g}",
                    "--jitter-ms",
                    f"{self.jitter_ms:g}",
                    "--loss",
                    f"{self.loss:g}",
                    "--seed",
                    str(self.seed),
                    "--rt-priority",
                    str(self.rt_priority),
                ],
                stdout=subprocess.PIPE,
                stderr=subprocess.STDOUT,
                text=True,
                preexec_fn=_die_with_parent,
            )
            if wait_for_line(self.forwarder, "READY", 20) is None:
                self.forwarder.kill()
                out, _ = self.forwarder.communicate(timeout=10)
                raise RuntimeError(
                    f"{DELAY_LINK_TOOL} did not report READY within 20 s "
                    f"(exit {self.forwarder.returncode}): {out.strip()}"
                )
            self._up = True
            return self
        except BaseException:
            self.close()
            raise

    def close(self):
        """Stop the test's processes, then the forwarder (keeping its summary), then delete both
        namespaces."""
        for p in self._procs:
            if p.poll() is None:
                p.kill()
        for p in self._procs:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                pass
        f, self.forwarder = self.forwarder, None
        if f is not None:
            if f.poll() is None:
                f.terminate()
            try:
                out, _ = f.communicate(timeout=10)
            except subprocess.TimeoutExpired:
                f.kill()
                out, _ = f.communicate(timeout=10)
            line = next((ln for ln in (out or "").splitlines() if ln.startswith("SUMMARY ")), None)
            if line:
                self.summary = json.loads(line[len("SUMMARY ") :])
        super().close()

    def stats(self):
        """The forwarder's counters now (SIGUSR1 -> its ``STATS`` line), as a dict; see
        tools/delay_link.py."""
        if self.forwarder is None or self.forwarder.poll() is not None:
            raise RuntimeError("DelayLink.stats: the forwarder is not running")
        self.forwarder.send_signal(signal.SIGUSR1)
        line = wait_for_line(self.forwarder, "STATS ", 10)
        if line is None:
            raise RuntimeError("DelayLink.stats: the forwarder did not answer SIGUSR1 within 10 s")
        return json.loads(line.split("STATS ", 1)[1])

    def dropped(self, side):
        """Packets leaving ``side`` that the forwarder dropped at random so far."""
        return self.stats()["a_to_b" if side == "a" else "b_to_a"]["dropped"]
