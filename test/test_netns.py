"""DDS over a real interface: two network namespaces joined by a veth pair (issue 8, "A real network path").

Each test builds its own pair of namespaces (:class:`netns_util.VethPair`, unique names, deleted on exit),
runs ROS 2 processes in both with Fast DDS restricted to UDPv4 (no shared memory, which would bypass the
veth) and subnet discovery, and checks from the veth byte counters that the traffic really crossed the
interface.  Skipped, with the reason, only where the machine forbids namespaces (not root, no veth).

What is measured and printed (``-s`` shows it; docs/NETWORK.md records the figures):

* a plain talker/listener (rclpy, std_msgs) across the veth;
* a lockstep-style ping-pong with the simulator's message types (Odometry out, JointState back, each
  round waits for the answer to the previous one): rounds per second = the lockstep throughput bound of
  one participant over this path, with RELIABLE and BEST_EFFORT QoS, without and with 1 % random loss
  (netfilter drop on the veth: the kernel has no netem, see :func:`netns_util.netem_status`);
* the simulator and a controller node in the two namespaces closing the loop in lockstep.
"""
import json
import os
import subprocess
import sys
import time

import pytest

import netns_util as nu
from conftest import next_domain_id

OK, REASON = nu.netns_status()
pytestmark = pytest.mark.skipif(not OK, reason=REASON or "network namespaces unavailable")

PY = sys.executable

TALKER = r"""
import sys, time, rclpy
from std_msgs.msg import String
rclpy.init()
n = rclpy.create_node('talker')
p = n.create_publisher(String, 'chatter', 10)
end = time.monotonic() + float(sys.argv[1])
i = 0
while time.monotonic() < end:
    p.publish(String(data=f'hello {i}'))
    i += 1
    rclpy.spin_once(n, timeout_sec=0.05)
"""

LISTENER = r"""
import sys, time, rclpy
from std_msgs.msg import String
rclpy.init()
n = rclpy.create_node('listener')
got = []
n.create_subscription(String, 'chatter', lambda m: got.append(m.data), 10)
end = time.monotonic() + float(sys.argv[1])
while time.monotonic() < end and len(got) < 20:
    rclpy.spin_once(n, timeout_sec=0.05)
print('RECEIVED', len(got), got[-1] if got else '', flush=True)
"""

# Ping-pong: 'echo' answers every Odometry on 'ping' with a JointState on 'pong' carrying the same stamp;
# 'ping' sends round k only after the answer to round k-1 (lockstep).  A round not answered within
# RESEND_S is offered again (as the simulator republishes its frame every 0.25 s) and counted as a stall.
PINGPONG = r"""
import json, sys, time, rclpy
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState
from rclpy.qos import QoSProfile, ReliabilityPolicy, HistoryPolicy
role, qos_name, rounds, budget_s = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4])
rel = ReliabilityPolicy.RELIABLE if qos_name == 'reliable' else ReliabilityPolicy.BEST_EFFORT
qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=20, reliability=rel)
rclpy.init()
n = rclpy.create_node('pp_' + role)
RESEND_S = 0.25
if role == 'echo':
    pub = n.create_publisher(JointState, 'pong', qos)
    def on_ping(m):
        r = JointState()
        r.header.stamp = m.header.stamp
        r.header.frame_id = 'echo'
        r.name = ['elevator', 'aileron', 'rudder', 'throttle']
        r.position = [0.0, 0.0, 0.0, 0.5]
        pub.publish(r)
    n.create_subscription(Odometry, 'ping', on_ping, qos)
    end = time.monotonic() + budget_s
    while time.monotonic() < end:
        rclpy.spin_once(n, timeout_sec=0.1)
    sys.exit(0)
pub = n.create_publisher(Odometry, 'ping', qos)
last = [-1]
n.create_subscription(JointState, 'pong', lambda m: last.__setitem__(0, m.header.stamp.sec * 1000000000 + m.header.stamp.nanosec), qos)
t_end = time.monotonic() + budget_s
while time.monotonic() < t_end and (pub.get_subscription_count() == 0 or n.count_publishers('pong') == 0):
    rclpy.spin_once(n, timeout_sec=0.05)
# warm-up round trip (discovery complete both ways)
msg = Odometry()
while time.monotonic() < t_end and last[0] != 0:
    msg.header.stamp.sec, msg.header.stamp.nanosec = 0, 0
    pub.publish(msg)
    t0 = time.monotonic()
    while time.monotonic() - t0 < RESEND_S and last[0] != 0:
        rclpy.spin_once(n, timeout_sec=0.01)
rtts, stalls, done = [], 0, 0
start = time.monotonic()
for k in range(1, rounds + 1):
    stamp = k * 10000000
    msg.header.stamp.sec, msg.header.stamp.nanosec = stamp // 1000000000, stamp % 1000000000
    msg.pose.pose.position.x = float(k)
    t0 = time.monotonic()
    pub.publish(msg)
    sent = t0
    while last[0] != stamp and time.monotonic() < t_end:
        rclpy.spin_once(n, timeout_sec=0.01)
        if last[0] != stamp and time.monotonic() - sent > RESEND_S:
            stalls += 1
            pub.publish(msg)
            sent = time.monotonic()
    if last[0] != stamp:
        break
    rtts.append(time.monotonic() - t0)
    done = k
elapsed = time.monotonic() - start
rtts.sort()
pct = lambda q: rtts[min(len(rtts) - 1, int(q * len(rtts)))] if rtts else float('nan')
print('RESULT ' + json.dumps({'qos': qos_name, 'rounds': done, 'elapsed_s': elapsed, 'stalls': stalls,
      'rate_hz': done / elapsed if elapsed > 0 else 0.0, 'rtt_p50_ms': 1e3 * pct(0.5),
      'rtt_p99_ms': 1e3 * pct(0.99), 'rtt_max_ms': 1e3 * (rtts[-1] if rtts else float('nan'))}), flush=True)
"""


@pytest.fixture
def veth():
    nu.cleanup_stale()
    pair = nu.VethPair()
    with pair:
        yield pair
    assert not pair.exists(), "namespaces left behind"


def _env(domain):
    env = dict(os.environ)
    env["PYTHONUNBUFFERED"] = "1"
    return nu.dds_env(env, domain)


def test_veth_pair_created_and_removed():
    pair = nu.VethPair()
    with pair:
        assert pair.exists()
        c = pair.counters("a")
        assert set(c) == {"tx_bytes", "rx_bytes", "tx_packets", "rx_packets"}
    assert not pair.exists()


def test_namespaces_removed_when_the_body_fails():
    pair = nu.VethPair()
    with pytest.raises(RuntimeError, match="boom"):
        with pair:
            raise RuntimeError("boom")
    assert not pair.exists()


def test_talker_listener_across_veth(veth):
    env = _env(next_domain_id())
    before = veth.counters("a")["tx_bytes"]
    talker = veth.popen("a", [PY, "-c", TALKER, "30"], env)
    listener = veth.popen("b", [PY, "-c", LISTENER, "30"], env)
    out, err = listener.communicate(timeout=60)
    talker.kill()
    talker.wait(timeout=10)
    assert listener.returncode == 0, err
    assert "RECEIVED 20 hello" in out, (out, err)
    sent = veth.counters("a")["tx_bytes"] - before
    assert sent > 20 * 20, f"only {sent} bytes left namespace a: the samples did not cross the veth"


def test_no_cross_talk_without_the_link():
    """Negative case: in two namespaces with no link between them the listener receives nothing."""
    pair_a, pair_b = nu.VethPair(), nu.VethPair()
    with pair_a, pair_b:
        env = _env(next_domain_id())
        talker = pair_a.popen("a", [PY, "-c", TALKER, "8"], env)
        listener = pair_b.popen("a", [PY, "-c", LISTENER, "6"], env)
        out, err = listener.communicate(timeout=60)
        talker.kill()
        talker.wait(timeout=10)
        assert "RECEIVED 0" in out, (out, err)


@pytest.mark.skipif(not nu.iptables_status()[0], reason=nu.iptables_status()[1])
@pytest.mark.parametrize("with_peers", [True, False], ids=["static-peers", "no-peers"])
def test_static_peers_without_multicast(with_peers):
    """Multicast dropped on the link (as on networks that do not carry it): LOCALHOST discovery +
    ROS_STATIC_PEERS = the other side's address connects the two sides; without the peers they never meet
    (negative case)."""
    pair = nu.VethPair(multicast=False)
    with pair:
        domain = next_domain_id()
        env_a, env_b = _env(domain), _env(domain)
        for env, other in ((env_a, "b"), (env_b, "a")):
            env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
            if with_peers:
                env["ROS_STATIC_PEERS"] = pair.addr[other]
        talker = pair.popen("a", [PY, "-c", TALKER, "30" if with_peers else "8"], env_a)
        listener = pair.popen("b", [PY, "-c", LISTENER, "30" if with_peers else "6"], env_b)
        out, err = listener.communicate(timeout=60)
        talker.kill()
        talker.wait(timeout=10)
        if with_peers:
            assert "RECEIVED 20 hello" in out, (out, err)
        else:
            assert "RECEIVED 0" in out, (out, err)


def _pingpong(veth, qos, rounds, budget_s=40.0, extra_env=None):
    env = _env(next_domain_id())
    env.update(extra_env or {})
    echo = veth.popen("b", [PY, "-c", PINGPONG, "echo", qos, str(rounds), str(budget_s + 10)], env)
    ping = veth.popen("a", [PY, "-c", PINGPONG, "ping", qos, str(rounds), str(budget_s)], env)
    out, err = ping.communicate(timeout=budget_s + 60)
    echo.kill()
    echo.wait(timeout=10)
    line = next((ln for ln in out.splitlines() if ln.startswith("RESULT ")), None)
    assert line, (out, err)
    return json.loads(line[len("RESULT "):])


@pytest.mark.parametrize("qos", ["reliable", "best_effort"])
def test_lockstep_pingpong_throughput(veth, qos):
    """Every round completes over the clean veth; the rate is the one-participant lockstep bound."""
    before = veth.counters("a")["tx_bytes"]
    res = _pingpong(veth, qos, rounds=1000)
    sent = veth.counters("a")["tx_bytes"] - before
    print(f"\nNETNS pingpong {qos} clean: {res['rate_hz']:.0f} rounds/s, rtt p50 {res['rtt_p50_ms']:.3f} ms "
          f"p99 {res['rtt_p99_ms']:.3f} ms max {res['rtt_max_ms']:.3f} ms, stalls {res['stalls']}, "
          f"{sent / max(res['rounds'], 1):.0f} B/round out of namespace a")
    assert res["rounds"] == 1000, res
    assert sent > 1000 * 300, "Odometry samples (>= 300 B each) did not cross the veth"
    assert res["rate_hz"] > 50.0, res   # far below any measured value (hundreds per second): only a dead path fails


@pytest.mark.skipif(not nu.iptables_status()[0], reason=nu.iptables_status()[1])
@pytest.mark.parametrize("qos", ["reliable", "best_effort", "reliable+heartbeat10ms"])
def test_lockstep_pingpong_under_one_percent_loss(veth, qos, tmp_path):
    """1 % random loss each way (netfilter on both veth ends; the kernel has no netem).

    Every variant finishes every round (the sender offers an unanswered frame again after 0.25 s, as the
    simulator does), what differs is the throughput and the worst round: with the default Fast DDS reliable
    writer a lost sample waits for the next heartbeat (3 s by default), best effort waits for the 0.25 s
    re-offer, and a reliable writer with a 10 ms heartbeat (:data:`netns_util.FASTDDS_LOSSY_LINK_XML`)
    repairs the loss within milliseconds.  Only the last is asserted to stay near the clean rate: it is the
    configuration docs/NETWORK.md recommends for a lossy link.
    """
    ok, reason = nu.netem_status(veth.ns["a"], veth.dev["a"])
    print(f"\nNETNS netem available: {ok} {reason}")
    env_extra = {}
    base_qos = qos
    if qos == "reliable+heartbeat10ms":
        xml = tmp_path / "fastdds_lossy_link.xml"
        xml.write_text(nu.FASTDDS_LOSSY_LINK_XML)
        env_extra["FASTRTPS_DEFAULT_PROFILES_FILE"] = str(xml)
        base_qos = "reliable"
    veth.add_loss("a", 0.01)
    veth.add_loss("b", 0.01)
    rounds = 300
    res = _pingpong(veth, base_qos, rounds=rounds, budget_s=60.0, extra_env=env_extra)
    dropped = veth.dropped("a") + veth.dropped("b")
    print(f"NETNS pingpong {qos} 1% loss: {res['rate_hz']:.0f} rounds/s, rtt p50 {res['rtt_p50_ms']:.3f} ms "
          f"p99 {res['rtt_p99_ms']:.3f} ms max {res['rtt_max_ms']:.1f} ms, stalls {res['stalls']}, "
          f"{dropped} packets dropped")
    assert dropped > 0, "the loss rule dropped nothing"
    assert res["rounds"] == rounds, res
    if qos == "reliable+heartbeat10ms":
        assert res["stalls"] == 0, res          # no round needed the 0.25 s re-offer
        assert res["rtt_max_ms"] < 250.0, res


# ----------------------------------------------------------------------------- the closed loop across the veth
OBSERVER = r"""
import json, sys, time, rclpy
from nav_msgs.msg import Odometry
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.qos import QoSProfile, ReliabilityPolicy
stop_s, budget_s = float(sys.argv[1]), float(sys.argv[2])
rclpy.init()
n = rclpy.create_node('netns_observer')
od, timing, state = [], {}, {'finished': False, 'stopped': ''}
def on_odom(m):
    od.append((m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec, time.monotonic(), m.pose.pose.position.z))
def on_diag(a):
    for s in a.status:
        if s.name == 'simulator: timing':
            timing.update({k.key: k.value for k in s.values})
        if s.name == 'simulator: lockstep':
            state['finished'] = state['finished'] or s.message == 'finished'
            if s.message.startswith('stopped'):
                state['stopped'] = s.message
n.create_subscription(Odometry, 'odom', on_odom, QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE))
n.create_subscription(DiagnosticArray, '/diagnostics', on_diag, 50)
end = time.monotonic() + budget_s
while time.monotonic() < end and not od:          # frame 0 (the simulator waits for the controller)
    rclpy.spin_once(n, timeout_sec=0.05)
print('READY', flush=True)
while time.monotonic() < end and not state['finished'] and not state['stopped']:
    rclpy.spin_once(n, timeout_sec=0.05)
t0 = next((w for t, w, _ in od if t >= 0.5), None)
t1 = od[-1][1] if od else None
t_last = od[-1][0] if od else 0.0
z = [z for t, _, z in od if t >= 0.5]
print('RESULT ' + json.dumps({'finished': state['finished'], 'stopped': state['stopped'],
      'last_t_s': od[-1][0] if od else 0.0, 'frames_per_s': (t_last - 0.5) / 0.01 / (t1 - t0) if t0 and t1 and t1 > t0 else 0.0,
      'z_min': min(z) if z else None, 'z_max': max(z) if z else None, 'latency_p50_ms': timing.get('latency_p50_ms'),
      'latency_p99_ms': timing.get('latency_p99_ms'), 'latency_max_ms': timing.get('latency_max_ms')}), flush=True)
"""


def _closed_loop(veth, stop_s, extra_env=None, loss=0.0, budget_s=90.0):
    """Simulator (+ observer) in namespace a, quad_controller in b; lockstep until ``stop_s`` of sim time."""
    env = _env(next_domain_id())
    env.update(extra_env or {})
    bin_dir = os.path.dirname(PY)
    if loss:
        veth.add_loss("a", loss)
        veth.add_loss("b", loss)
    before = veth.counters("a")
    sim = veth.popen("a", [os.path.join(bin_dir, "simulator"), "--ros-args", "-p", "vehicle:=x500",
                           "-p", "mode:=lockstep", "-p", "lockstep_controllers:=[quad_controller]",
                           "-p", "initial.altitude_m:=10.0", "-p", f"stop_at_s:={stop_s}",
                           "-p", "lockstep_timeout_s:=10.0"], env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    obs = veth.popen("a", [PY, "-c", OBSERVER, str(stop_s), str(budget_s)], env)
    assert nu.wait_for_line(obs, "READY", 60), "observer saw no frame 0"
    ctl = veth.popen("b", [os.path.join(bin_dir, "quad_controller"), "--ros-args", "-p", "vehicle:=x500"], env,
                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    out, err = obs.communicate(timeout=budget_s + 60)
    line = next((ln for ln in out.splitlines() if ln.startswith("RESULT ")), None)
    assert line, (out, err)
    res = json.loads(line[len("RESULT "):])
    res["bytes_a_to_b"] = veth.counters("a")["tx_bytes"] - before["tx_bytes"]
    res["bytes_b_to_a"] = veth.counters("a")["rx_bytes"] - before["rx_bytes"]
    res["dropped"] = veth.dropped("a") + veth.dropped("b") if loss else 0
    for p in (ctl, sim):
        p.send_signal(2)
        try:
            p.wait(timeout=20)
        except subprocess.TimeoutExpired:
            p.kill()
    return res


def test_lockstep_closed_loop_across_veth(veth):
    """The simulator waits every frame for quad_controller, which runs in the other namespace: the loop
    closes only through DDS over the veth.  The x500 must hold its 10 m hover (within 5 cm: the trimmed
    hover is an equilibrium of the controlled plant) and every frame's answer must cross the link."""
    stop_s = 4.0
    res = _closed_loop(veth, stop_s)
    print(f"\nNETNS closed loop lockstep (x500 + quad_controller across the veth): {res['frames_per_s']:.0f} frames/s "
          f"({res['frames_per_s'] * 0.01:.2f}x real time), state->command latency p50 {res['latency_p50_ms']} ms "
          f"p99 {res['latency_p99_ms']} ms, {res['bytes_a_to_b'] / (stop_s * 100):.0f} B/frame sim->ctl, "
          f"{res['bytes_b_to_a'] / (stop_s * 100):.0f} B/frame ctl->sim")
    assert res["finished"], res
    assert abs(res["last_t_s"] - stop_s) < 1e-9, res
    assert 9.95 <= res["z_min"] and res["z_max"] <= 10.05, res
    # odom + imu + air data + actuators + euler + rates + rotors >= 7 samples/frame of >= 60 B each
    assert res["bytes_a_to_b"] > stop_s * 100 * 400, res
    assert res["bytes_b_to_a"] > stop_s * 100 * 60, res     # one JointState answer per frame


@pytest.mark.skipif(not nu.iptables_status()[0], reason=nu.iptables_status()[1])
@pytest.mark.parametrize("profile", ["default", "heartbeat10ms"])
def test_lockstep_closed_loop_under_loss(veth, tmp_path, profile):
    """1 % random loss each way.  The loop must still finish (reliable QoS + the simulator's re-offer);
    the figure of merit is the throughput, printed for docs/NETWORK.md."""
    extra = {}
    if profile == "heartbeat10ms":
        xml = tmp_path / "fastdds_lossy_link.xml"
        xml.write_text(nu.FASTDDS_LOSSY_LINK_XML)
        extra["FASTRTPS_DEFAULT_PROFILES_FILE"] = str(xml)
    stop_s = 2.0
    res = _closed_loop(veth, stop_s, extra_env=extra, loss=0.01, budget_s=150.0)
    print(f"\nNETNS closed loop lockstep, 1% loss, {profile}: {res['frames_per_s']:.0f} frames/s, latency p50 "
          f"{res['latency_p50_ms']} ms p99 {res['latency_p99_ms']} ms max {res['latency_max_ms']} ms, "
          f"{res['dropped']} packets dropped")
    assert res["finished"], res
    assert res["dropped"] > 0
    assert 9.95 <= res["z_min"] and res["z_max"] <= 10.05, res
