"""``make demo``: the main job on built-in defaults.

For now a headless nonlinear run of a reference rigid body (torque-free asymmetric body spinning
near its major axis plus a gravity drop) that prints a short summary of its conserved quantities.
Later issues grow it into the 747 closed-loop lockstep flight through ROS nodes.
"""
import argparse
import sys

import numpy as np

from flight_sim import rigid_body
from flight_sim.integrate import RK4
from flight_sim.plant import ConstantForcePlant


def torque_free_run(duration_s=20.0, dt_s=0.001):
    """Integrate a torque-free asymmetric body; returns (energy drift, momentum drift) relative."""
    j = rigid_body.inertia_tensor(1.0, 2.0, 3.0)
    mp = rigid_body.MassProperties(1.0, j)
    plant = ConstantForcePlant(mp, g=0.0)
    x = np.zeros(rigid_body.N_STATES)
    x[3] = 1.0
    x[10:13] = (0.1, 0.05, 2.0)
    stepper = RK4(plant.rhs, rigid_body.N_STATES, plant.post_step)

    def invariants(state):
        w = state[10:13]
        h_frd = j @ w
        h_ned = rigid_body.frames.dcm_ned_from_frd(state[3:7]) @ h_frd
        return 0.5 * w @ h_frd, h_ned

    e0, h0 = invariants(x)
    n = int(round(duration_s / dt_s))
    for k in range(n):
        stepper.step(k * dt_s, x, None, dt_s)
    e1, h1 = invariants(x)
    return abs(e1 - e0) / e0, np.linalg.norm(h1 - h0) / np.linalg.norm(h0), n


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.parse_args(argv)
    de, dh, n = torque_free_run()
    print("flight_stack demo: torque-free rigid body, RK4, dt = 1 ms")
    print(f"  steps: {n}")
    print(f"  relative kinetic-energy drift:     {de:.2e}")
    print(f"  relative angular-momentum drift:   {dh:.2e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
