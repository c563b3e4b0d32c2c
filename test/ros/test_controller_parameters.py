"""The quad_controller's parameters over DDS (issue 17, item 8).

* Its start-up line named no gains file (``gains ,``): the default ``gains_file`` is empty and the
  file read is ``quad_<vehicle>``; the line must name it.
* ``-p tuning.attitude_omega_n_radps:=6`` is an integer for a double (rclpy refused it at start).
* ``ros2 param set /quad_controller tuning.attitude_omega_n_radps 0.5`` was accepted and the x500
  drifted 18 m into the ground: the hover closed loop A − BK is unstable there (0.24 ± 0.75i 1/s,
  docs/quadrotor.md), so the change must be refused with that reason and the gains kept.
"""

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

rclpy = pytest.importorskip("rclpy")
from rcl_interfaces.msg import Parameter as ParameterMsg  # noqa: E402 (after importorskip)
from rcl_interfaces.msg import ParameterType, ParameterValue  # noqa: E402 (after importorskip)
from rcl_interfaces.srv import GetParameters, SetParameters  # noqa: E402 (after importorskip)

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


def test_quad_controller_names_its_gains_takes_integers_and_refuses_unstable_tuning(
    ros_env, monkeypatch, tmp_path
):
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    log = open(tmp_path / "quad_controller.log", "w")
    proc = subprocess.Popen(
        [
            str(VENV_BIN / "quad_controller"),
            "--ros-args",
            "-p",
            "tuning.attitude_omega_n_radps:=6",
        ],
        env=ros_env,
        stdout=log,
        stderr=subprocess.STDOUT,
        text=True,
    )
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=int(ros_env["ROS_DOMAIN_ID"]))
    node = rclpy.create_node("param_probe", context=ctx)
    ex = rclpy.executors.SingleThreadedExecutor(context=ctx)
    ex.add_node(node)
    name = "tuning.attitude_omega_n_radps"
    try:
        get = node.create_client(GetParameters, "/quad_controller/get_parameters")
        put = node.create_client(SetParameters, "/quad_controller/set_parameters")
        _spin_until(
            ex,
            lambda: put.service_is_ready() or proc.poll() is not None,
            START_TIMEOUT_S,
            "quad_controller",
        )
        assert proc.poll() is None, Path(log.name).read_text()

        def value():
            fut = get.call_async(GetParameters.Request(names=[name]))
            _spin_until(ex, fut.done, EVENT_TIMEOUT_S, "get_parameters")
            return fut.result().values[0]

        v = value()
        assert v.type == ParameterType.PARAMETER_DOUBLE and v.double_value == 6.0
        pv = ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=0.5)
        fut = put.call_async(SetParameters.Request(parameters=[ParameterMsg(name=name, value=pv)]))
        _spin_until(ex, fut.done, EVENT_TIMEOUT_S, "set_parameters")
        r = fut.result().results[0]
        assert not r.successful and "not stable" in r.reason and "longitudinal" in r.reason, r
        assert value().double_value == 6.0  # refused: unchanged
    finally:
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
        try:
            code = proc.wait(timeout=30.0)
        except subprocess.TimeoutExpired:
            kill_hung(proc)
            code = "hung"
        node.destroy_node()
        ex.shutdown()
        rclpy.shutdown(context=ctx)
    text = Path(log.name).read_text()
    assert code == 0, text[-3000:]
    assert "gains quad_x500," in text, text[:2000]
