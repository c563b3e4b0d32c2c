"""The simulator node flies the 747 in turbulence (issue 14, deliverable 2), over DDS with the
simulator as a subprocess and this test process as the lockstep participant
(``test_nodes.Probe``; own ROS domain, localhost discovery).

* With ``environment.turbulence_model:=dryden`` (moderate, a seed) the published ``aero/air_data``
  alpha departs from the calm trim: calm, the trimmed 747 with trim inputs holds alpha within
  1e-5 rad over 1 s (the trim residual); in moderate turbulence (sigma_w = 1.40 m/s at 40,000 ft,
  V = 236 m/s: sigma_alpha ~ 6e-3 rad) the spread of alpha over 1 s exceeds 1e-3 rad.
* Two lockstep runs with the same parameters publish bit-identical ``aero/state`` (the turbulence
  depends on the seed and the frame index only, not on wall time or message timing).
* A bad value (``environment.turbulence_severity:=extreme``) exits 2 naming the parameter.
"""

from sensor_msgs.msg import JointState

from node_harness import (  # noqa: F401 (pytest fixture)
    FRAME_NS,
    START_TIMEOUT_S,
    fly_frames_with_probe,
    log_text,
    probe_env,
    start,
    stop,
)

N_FRAMES = 100
TURBULENT = [
    "-p", "environment.turbulence_model:=dryden",
    "-p", "environment.turbulence_severity:=moderate",
    "-p", "environment.turbulence_seed:=7",
]  # fmt: skip


def _fly(env, tmp_path, extra):
    topics = {
        "aero/air_data": (JointState, lambda m: dict(zip(m.name, m.position, strict=True))),
        "aero/state": (JointState, lambda m: tuple(m.position)),
    }
    got, _ = fly_frames_with_probe(
        env, tmp_path, ["-p", "vehicle:=b747_cruise", *extra], topics, N_FRAMES
    )
    return got["aero/air_data"], got["aero/state"]


def test_turbulent_flight_is_published_and_repeatable(probe_env, tmp_path):
    calm_air, _ = _fly(probe_env, tmp_path, [])
    air_a, state_a = _fly(probe_env, tmp_path, TURBULENT)
    air_b, state_b = _fly(probe_env, tmp_path, TURBULENT)
    stamps = [k * FRAME_NS for k in range(N_FRAMES)]
    calm = [calm_air[t]["alpha_rad"] for t in stamps]
    turb = [air_a[t]["alpha_rad"] for t in stamps]
    print(f"alpha spread over 1 s: calm {max(calm) - min(calm):.3e}, turbulent "
          f"{max(turb) - min(turb):.3e} rad")  # fmt: skip
    assert max(calm) - min(calm) < 1e-5
    assert max(turb) - min(turb) > 1e-3
    assert [state_a[t] for t in stamps] == [state_b[t] for t in stamps]
    assert [air_a[t] for t in stamps] == [air_b[t] for t in stamps]


def test_bad_environment_parameter_exits_naming_it(probe_env, tmp_path):
    sim = start(
        "simulator",
        ["-p", "vehicle:=b747_cruise", "-p", "environment.turbulence_severity:=extreme"],
        probe_env,
        tmp_path,
    )
    try:
        code = sim.wait(timeout=START_TIMEOUT_S)
    finally:
        stop([sim])
    text = log_text(sim)
    assert code == 2, text
    assert "turbulence_severity" in text
    assert "Traceback" not in text
