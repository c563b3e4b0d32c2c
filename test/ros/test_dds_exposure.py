"""A flight_stack node started the default way is reachable from this host only (issue 18, item 4).

Before: with ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` every node still bound UDP on 0.0.0.0
(rmw_fastrtps's localhost mode adds a UDPv4 transport without an interface list), and a node
started with nothing set used ROS's default range SUBNET: multicast discovery on every interface.
Now every executable selects ``config/dds/flight_stack_local.xml`` before ``rclpy.init``
(:mod:`flight_ros.dds_profile`): every UDP socket of the process is bound to 127.0.0.1.  The
sockets are read from ``/proc/<pid>/fd`` and ``/proc/<pid>/net/udp`` (:func:`netns_util.
udp_bindings`), the kernel's own table, not from anything the node reports.

Negative case: with the opt-in ``FLIGHT_STACK_DDS_NETWORK=1`` the same node binds 0.0.0.0 (the
check sees exposure where there is some).  The cross-namespace injection attempt of the issue is in
test/slow/test_netns.py (needs root).  Interoperation with participants that do not use the
profile (the tests' own rclpy clients, the ros2 CLI with LOCALHOST) is what every other ROS test
of the suite exercises: their environment (``ros_env``) sets LOCALHOST, their nodes now run the
profile.
"""

import subprocess
import time

import pytest

from netns_util import udp_bindings

#: Fast DDS opens 4-6 UDP sockets per participant (discovery and user unicast receivers, senders);
#: the check waits until at least this many exist and the set has been stable for 1 s.
MIN_SOCKETS = 3


def _bindings_when_settled(proc, timeout_s=60.0):
    deadline = time.monotonic() + timeout_s
    last, since = None, time.monotonic()
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise AssertionError(f"node exited with {proc.returncode}: {proc.stderr.read()}")
        now = udp_bindings(proc.pid)
        if now != last:
            last, since = now, time.monotonic()
        elif len(now) >= MIN_SOCKETS and time.monotonic() - since >= 1.0:
            return now
        time.sleep(0.1)
    raise AssertionError(f"no settled set of UDP sockets within {timeout_s} s: {last}")


def _start(env, argv):
    return subprocess.Popen(
        argv, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True
    )


def _stop(proc):
    proc.send_signal(2)
    try:
        return proc.wait(timeout=20)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
        return None


def _default_env(ros_env, **extra):
    env = dict(ros_env)
    for key in (
        "ROS_AUTOMATIC_DISCOVERY_RANGE",
        "FASTRTPS_DEFAULT_PROFILES_FILE",
        "FLIGHT_STACK_DDS_NETWORK",
        "ROS_STATIC_PEERS",
        "FASTDDS_BUILTIN_TRANSPORTS",
        "ROS_LOCALHOST_ONLY",
    ):
        env.pop(key, None)
    env.update(extra)
    return env


@pytest.mark.parametrize(
    "extra",
    [{}, {"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}, {"ROS_LOCALHOST_ONLY": "1"}],
    ids=["nothing-set", "LOCALHOST", "LOCALHOST_ONLY"],
)
def test_simulator_binds_loopback_only(ros_env, extra):
    proc = _start(_default_env(ros_env, **extra), ["simulator"])
    try:
        sockets = _bindings_when_settled(proc)
    finally:
        rc = _stop(proc)
    assert rc == 0
    exposed = [(a, p) for a, p in sockets if a != "127.0.0.1"]
    assert not exposed, f"UDP sockets not on loopback: {exposed} (all: {sockets})"


def test_network_opt_in_binds_every_interface(ros_env):
    """Negative case: the opt-in gives ROS's defaults back (SUBNET: 0.0.0.0, multicast)."""
    proc = _start(_default_env(ros_env, FLIGHT_STACK_DDS_NETWORK="1"), ["simulator"])
    try:
        sockets = _bindings_when_settled(proc)
    finally:
        rc = _stop(proc)
    assert rc == 0
    assert any(a == "0.0.0.0" for a, _ in sockets), sockets


def test_subnet_without_the_opt_in_is_refused_with_one_line(ros_env):
    proc = _start(_default_env(ros_env, ROS_AUTOMATIC_DISCOVERY_RANGE="SUBNET"), ["simulator"])
    try:
        sockets = _bindings_when_settled(proc)
    finally:
        rc = _stop(proc)
    err = proc.stderr.read()
    assert rc == 0
    assert all(a == "127.0.0.1" for a, _ in sockets), sockets
    assert (
        "simulator: ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET ignored: this process talks to this "
        "host only (set FLIGHT_STACK_DDS_NETWORK=1 to reach other hosts; docs/NETWORK.md)"
    ) in err
