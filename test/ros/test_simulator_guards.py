"""The simulator's guards against a careless or hostile neighbour (issue 18 items 1 and 3, issue 17
item 8), over DDS with the simulator as a subprocess and this test process as the probe
(``test_nodes.Probe``; own ROS domain, localhost discovery).

* Two simulators in one domain: the second refuses to run on (exit status 2, the reason and the
  domain in its log) once it receives the first one's ``/clock``; the first, older than the
  newcomer window (``simulator_domain.YOUNG_S``), reports the intrusion (``simulator: domain`` at
  ERROR on ``/diagnostics``, and its log) and runs on; a second clock that keeps coming (here
  from the probe, as a ``replay`` into the live domain would) stops it too (status 2).  Alone, a
  simulator reports ``simulator: domain`` OK and runs on (negative case); a simulator restarted
  at once after SIGKILL, while the dead one is still listed in the graph, is not refused
  (test_faults.test_simulator_killed_controller_reports_stale_then_resumes).
* ``/diagnostics`` is stamped with sim time, like the controllers' diagnostics on the same topic
  (its stamp equals the ``t_s`` it reports while the run waits for the probe).
* A command naming one channel twice is refused whole (neither value applied, not a lockstep
  answer), counted as ``probe.duplicate_channel`` and logged with the reason.
* A second writer answering under the participant's name is reported (``sender_changes.probe``,
  an event naming the publishers of ``actuator_cmd``); the participant's publisher GID is listed
  (``sender.probe``).
"""

import signal
import subprocess
import time

import pytest
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from test_nodes import (  # noqa: F401 (pytest fixture)
    FRAME_NS,
    START_TIMEOUT_S,
    Probe,
    log_text,
    probe_env,
    stamp_ns,
    start,
    stop,
)


def _level(status):
    lv = status.level
    return lv[0] if isinstance(lv, (bytes, bytearray)) else int(lv)


def _domain_statuses(probe, vehicle):
    return [
        st
        for arr in probe.diag
        for st in arr.status
        if st.name == "simulator: domain" and st.hardware_id == vehicle
    ]


def test_a_second_simulator_in_the_domain_is_refused(probe_env, tmp_path):
    rt = ["-p", "mode:=realtime", "-p", "rate_hz:=100.0"]
    first = start("simulator", ["-p", "vehicle:=b747_cruise", *rt], probe_env, tmp_path)
    probe = Probe(probe_env)
    second = None
    try:
        # alone: domain OK for 6 s of checks (past the newcomer window of 5 s), running
        probe.spin_until(
            lambda: len(_domain_statuses(probe, "b747_cruise")) >= 12,
            START_TIMEOUT_S,
            "six seconds of the first simulator's diagnostics",
        )
        assert all(_level(st) == 0 for st in _domain_statuses(probe, "b747_cruise"))
        assert first.poll() is None, log_text(first)

        second = start("simulator", ["-p", "vehicle:=x500", *rt], probe_env, tmp_path)
        try:
            code = second.wait(timeout=START_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            code = "still running"
        text = log_text(second)
        assert code == 2, text
        assert "refusing to run on" in text and "ROS_DOMAIN_ID" in text, text
        assert "Traceback" not in text
        probe.spin_until(
            lambda: any(_level(st) == 2 for st in _domain_statuses(probe, "b747_cruise")),
            10.0,
            "the first simulator reporting the second on /diagnostics",
        )
        first_log = log_text(first)
        assert "another /clock source" in first_log, first_log
        assert first.poll() is None and "refusing" not in first_log, first_log  # it ran on

        # a second clock that keeps coming (a replay into the live domain) stops it too
        from rosgraph_msgs.msg import Clock

        clock = probe.node.create_publisher(Clock, "/clock", 10)
        end = time.monotonic() + 30.0
        while first.poll() is None and time.monotonic() < end:
            clock.publish(Clock())
            probe.spin_for(0.02)
        assert first.poll() == 2, log_text(first)
        assert "refusing to run on" in log_text(first)
    finally:
        probe.close()
        codes = stop([p for p in (first, second) if p is not None])
    assert codes[0] == 2, log_text(first)


def test_sim_time_diagnostics_duplicate_channels_and_a_second_sender(probe_env, tmp_path):
    sim = start(
        "simulator",
        [
            "-p",
            "vehicle:=b747_cruise",
            "-p",
            "lockstep_controllers:=[probe]",
            "-p",
            f"startup_timeout_s:={START_TIMEOUT_S}",
            "-p",
            "lockstep_timeout_s:=60.0",
        ],
        probe_env,
        tmp_path,
    )
    probe = Probe(probe_env)
    try:
        probe.wait_frame(0, START_TIMEOUT_S)
        for k in range(5):
            probe.answer(k * FRAME_NS)
            probe.wait_frame((k + 1) * FRAME_NS)
        t_ns = 5 * FRAME_NS

        # /diagnostics stamped with sim time: the run waits at t = 50 ms
        probe.diag.clear()
        probe.spin_until(lambda: len(probe.diag) >= 2, 10.0, "two diagnostics")
        lock = next(st for st in probe.diag[-1].status if st.name == "simulator: lockstep")
        values = {kv.key: kv.value for kv in lock.values}
        assert stamp_ns(probe.diag[-1].header.stamp) == t_ns, probe.diag[-1].header.stamp
        assert values["t_s"] == f"{t_ns * 1e-9:.6f}"

        # one channel twice: refused whole, no answer
        neutral = probe.act[t_ns]["elevator"]
        probe.answer(t_ns, ["elevator", "elevator"], [neutral + 0.1, neutral + 0.2])
        probe.spin_until(
            lambda: (
                (probe.diag_values("simulator: commands")[0] or {}).get("probe.duplicate_channel")
                == "1"
            ),
            10.0,
            "the duplicate counted",
        )
        assert t_ns + FRAME_NS not in probe.odom  # not an answer: the frame still waits
        probe.answer(t_ns)
        probe.wait_frame(t_ns + FRAME_NS)
        assert probe.act[t_ns + FRAME_NS]["elevator"] == pytest.approx(neutral, abs=1e-12)
        assert "a channel named twice" in log_text(sim)
        t_ns += FRAME_NS

        # the GID of the node named like the participant is listed
        probe.spin_until(
            lambda: (
                len((probe.diag_values("simulator: lockstep")[0] or {}).get("sender.probe", ""))
                == 32
            ),
            10.0,
            "the probe's publisher GID in the diagnostics",
        )
        # a second writer under the same name
        other = probe.node.create_publisher(
            JointState,
            "actuator_cmd",
            QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE),
        )
        probe.spin_until(
            lambda: other.get_subscription_count() > 0, 10.0, "the second writer matched"
        )
        for _ in range(3):
            probe.answer(t_ns)  # first writer, rising numbers
            m = JointState()
            m.header.stamp.sec, m.header.stamp.nanosec = divmod(t_ns, 1_000_000_000)
            m.header.frame_id = "probe"
            other.publish(m)  # second writer: numbers from 1
            probe.wait_frame(t_ns + FRAME_NS)
            t_ns += FRAME_NS
        probe.spin_until(
            lambda: any("the sender answering as 'probe' changed" in e for e in probe.events()),
            10.0,
            "the change of sender reported",
        )
        values = probe.diag_values("simulator: lockstep")[0]
        assert int(values["sender_changes.probe"]) >= 1, values
        event = next(e for e in probe.events() if "answering as 'probe' changed" in e)
        assert "/probe (gid " in event, event
        assert sim.poll() is None, log_text(sim)
    finally:
        probe.close()
        codes = stop([sim], signal.SIGTERM)
    assert codes == [0], log_text(sim)
    assert "Traceback" not in log_text(sim)
