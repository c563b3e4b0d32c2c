"""Closed-loop quadrotor steps per second: flight_stack vs rotorpy (issue 4 benchmark; goal >= 100x).

Both sides fly the Crazyflie 2.x (ours: config/vehicles/crazyflie.yaml, rotorpy: its
``crazyflie_params``) with their own cascaded controller (ours: the seed's pole-placement autopilot;
rotorpy: ``SE3Control``) towards a 1 m lateral setpoint, one controller update + one plant step of
the same dt per closed-loop step.  rotorpy integrates each step with scipy ``solve_ivp`` (its default);
ours with fixed-step RK4 (flight_sim.integrate).  Prints ``BENCH quadrotor_closed_loop_steps ...``.
"""
import time

import numpy as np

DT_S = 0.005
SIM_TIME_S = 10.0


def ours_steps_per_s(sim_time_s=SIM_TIME_S, dt=DT_S):
    from flight_control.quadrotor import QuadSetpoint, controller_from_files
    from flight_sim.integrate import RK4

    plant, ctl, _ = controller_from_files("crazyflie")
    x = plant.initial_state()
    sp = QuadSetpoint((0.0, 1.0, 0.0), 0.0)
    rk = RK4(plant.rhs, x.size, plant.post_step)
    n = int(round(sim_time_s / dt))
    t = 0.0
    t0 = time.perf_counter()
    for _ in range(n):
        u = ctl.step(t, x, sp)
        rk.step(t, x, u, dt)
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
    flat = {"x": np.array([0.0, 1.0, 0.0]), "x_dot": np.zeros(3), "x_ddot": np.zeros(3), "x_dddot": np.zeros(3),
            "x_ddddot": np.zeros(3), "yaw": 0.0, "yaw_dot": 0.0, "yaw_ddot": 0.0}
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
    ours = ours_steps_per_s()
    try:
        peer = rotorpy_steps_per_s(sim_time_s=2.0)
    except ImportError as exc:
        print(f"# rotorpy not available ({exc}); install requirements-bench.txt")
        print(f"BENCH quadrotor_closed_loop_steps ours={ours:.0f} unit=steps/s")
        return
    print(f"BENCH quadrotor_closed_loop_steps ours={ours:.0f} peer={peer:.0f} ratio={ours / peer:.1f} unit=steps/s")


if __name__ == "__main__":
    main()
