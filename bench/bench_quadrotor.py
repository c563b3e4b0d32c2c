"""Closed-loop quadrotor steps per second: flight_stack vs rotorpy (issue 4 benchmark; goal >=
100x).

Both sides fly the Crazyflie 2.x (ours: config/vehicles/crazyflie.yaml, rotorpy: its
``crazyflie_params``) with their own cascaded controller (ours: the seed's pole-placement
autopilot; rotorpy: ``SE3Control``) towards a 1 m lateral setpoint, one controller update + one
plant step of the same dt per closed-loop step.  rotorpy integrates each step with scipy
``solve_ivp`` (its default); ours with fixed-step RK4 (numba-compiled kernels when numba is
installed).  Prints ``BENCH quadrotor_closed_loop_steps ...``.
"""

import time

import numpy as np

DT_S = 0.005
SIM_TIME_S = 10.0


def ours_steps_per_s(sim_time_s=SIM_TIME_S, dt=DT_S, fused=False):
    """Our closed loop: ``controller.step`` + ``plant.step`` from Python per step, or
    ``controller.run`` (fused)."""
    from flight_control.quadrotor import QuadSetpoint, controller_from_files

    plant, ctl, _ = controller_from_files("crazyflie")
    sp = QuadSetpoint((0.0, 1.0, 0.0), 0.0)
    warm = plant.initial_state()
    ctl.run(plant, 0.0, warm, sp, dt, 2)  # compile / load the numba cache outside the timing
    plant.step(0.0, warm, ctl.step(0.0, warm, sp), dt)
    x = plant.initial_state()
    n = int(round(sim_time_s / dt))
    t = 0.0
    t0 = time.perf_counter()
    if fused:
        ctl.run(plant, 0.0, x, sp, dt, n)
    else:
        for _ in range(n):
            u = ctl.step(t, x, sp)
            plant.step(t, x, u, dt)
            t += dt
    elapsed = time.perf_counter() - t0
    if not np.all(np.isfinite(x)) or abs(x[1] - 1.0) > 0.5:
        raise RuntimeError(f"our closed loop did not fly the step (y = {x[1]:.3f} m)")
    return n / elapsed


def rotorpy_steps_per_s(sim_time_s=SIM_TIME_S, dt=DT_S):
    from rotorpy.controllers.quadrotor_control import SE3Control
    from rotorpy.vehicles.crazyflie_params import quad_params
    from rotorpy.vehicles.multirotor import Multirotor

    vehicle = Multirotor(quad_params)
    controller = SE3Control(quad_params)
    state = {k: np.array(v, dtype=float) for k, v in vehicle.initial_state.items()}
    flat = {
        "x": np.array([0.0, 1.0, 0.0]),
        "x_dot": np.zeros(3),
        "x_ddot": np.zeros(3),
        "x_dddot": np.zeros(3),
        "x_ddddot": np.zeros(3),
        "yaw": 0.0,
        "yaw_dot": 0.0,
        "yaw_ddot": 0.0,
    }
    n = int(round(sim_time_s / dt))
    t = 0.0
    t0 = time.perf_counter()
    for _ in range(n):
        control = controller.update(t, state, flat)
        state = vehicle.step(state, control, dt)
        t += dt
    elapsed = time.perf_counter() - t0
    if not np.all(np.isfinite(state["x"])) or abs(state["x"][1] - 1.0) > 0.5:
        raise RuntimeError(f"rotorpy closed loop did not fly the step (y = {state['x'][1]:.3f} m)")
    return n / elapsed


def main():
    from flight_sim.quadrotor import HAVE_NUMBA

    # Best of three runs each (the machine is shared; the best run is the least disturbed one).
    ours = max(ours_steps_per_s(sim_time_s=3 * SIM_TIME_S) for _ in range(3))
    fused = max(ours_steps_per_s(sim_time_s=30 * SIM_TIME_S, fused=True) for _ in range(3))
    print(
        f"# ours: numba kernels {'on' if HAVE_NUMBA else 'off (pure Python)'}; dt = {DT_S} s; "
        "quadrotor_closed_loop_steps = one Python call each to controller.step and plant.step per "
        "step; "
        "quadrotor_closed_loop_steps_fused = controller.run (whole loop compiled)"
    )
    try:
        peer = max(rotorpy_steps_per_s(sim_time_s=2.0) for _ in range(3))
    except ImportError as exc:
        print(f"# rotorpy not available ({exc}); install requirements-bench.txt")
        print(f"BENCH quadrotor_closed_loop_steps ours={ours:.0f} unit=steps/s")
        print(f"BENCH quadrotor_closed_loop_steps_fused ours={fused:.0f} unit=steps/s")
        return
    print(
        f"BENCH quadrotor_closed_loop_steps ours={ours:.0f} peer={peer:.0f} "
        f"ratio={ours / peer:.1f} unit=steps/s"
    )
    print(
        f"BENCH quadrotor_closed_loop_steps_fused ours={fused:.0f} peer={peer:.0f} "
        f"ratio={fused / peer:.1f} unit=steps/s"
    )


if __name__ == "__main__":
    main()
