"""Integers for double parameters on the simulator and the analysis node (issue 17 item 8: users
type ``-p rate_hz:=100`` or ``ros2 param set ... 2``; rclpy types that as an integer and refused it
for a double, "Wrong parameter type").  Both nodes must start with integer overrides and report the
values as doubles (a live set request takes the same pre-set callback as the controllers',
test_controller_parameters.py)."""

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

rclpy = pytest.importorskip("rclpy")
from rcl_interfaces.msg import ParameterType  # noqa: E402 (after importorskip)
from rcl_interfaces.srv import GetParameters  # noqa: E402 (after importorskip)

from conftest import kill_hung  # noqa: E402 (after importorskip)

VENV_BIN = Path(sys.executable).parent
START_TIMEOUT_S = 90.0
EVENT_TIMEOUT_S = 30.0


def _spin_until(executor, predicate, timeout_s, what):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if predicate():
            return
        executor.spin_once(timeout_sec=0.05)
    if not predicate():
        raise AssertionError(f"timed out after {timeout_s:g} s waiting for {what}")


@pytest.mark.parametrize(
    ("exe", "node_name", "args", "expected"),
    [
        (
            "simulator",
            "simulator",
            ["-p", "vehicle:=b747_cruise", "-p", "initial.airspeed_mps:=230"],
            {"initial.airspeed_mps": 230.0},
        ),
        (
            "analysis",
            "analysis",
            ["-p", "flush_period_s:=2", "-p", "vehicle:=b747_cruise"],
            {"flush_period_s": 2.0},
        ),
    ],
)
def test_integer_overrides_of_doubles_are_taken_as_doubles(
    ros_env, tmp_path, exe, node_name, args, expected
):
    if exe == "analysis":
        args = [*args, "-p", f"bag:={tmp_path / 'bag'}"]
    log = open(tmp_path / f"{exe}.log", "w")
    proc = subprocess.Popen(
        [str(VENV_BIN / exe), "--ros-args", *args],
        env=ros_env,
        stdout=log,
        stderr=subprocess.STDOUT,
        text=True,
    )
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=int(ros_env["ROS_DOMAIN_ID"]))
    node = rclpy.create_node("int_param_probe", context=ctx)
    ex = rclpy.executors.SingleThreadedExecutor(context=ctx)
    ex.add_node(node)
    try:
        get = node.create_client(GetParameters, f"/{node_name}/get_parameters")
        _spin_until(
            ex, lambda: get.service_is_ready() or proc.poll() is not None, START_TIMEOUT_S, exe
        )
        assert proc.poll() is None, Path(log.name).read_text()[-3000:]
        fut = get.call_async(GetParameters.Request(names=list(expected)))
        _spin_until(ex, fut.done, EVENT_TIMEOUT_S, "get_parameters")
        for (name, want), v in zip(expected.items(), fut.result().values, strict=True):
            assert v.type == ParameterType.PARAMETER_DOUBLE and v.double_value == want, (name, v)
    finally:
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=30.0)
        except subprocess.TimeoutExpired:
            kill_hung(proc)
        node.destroy_node()
        ex.shutdown()
        rclpy.shutdown(context=ctx)
