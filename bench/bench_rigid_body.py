"""Benchmark: steps per second of our 13-state rigid-body EOM + RK4 vs JSBSim's 737 at the same dt.

Ours: :class:`flight_sim.plant.ConstantForcePlant` (constant FRD force and moment plus gravity),
one Python call per step, as the simulator node does:

* ``rigid_body_steps``: ``plant.step(t, x, u, dt)``, the compiled whole-step RK4 kernel;
* ``rigid_body_steps_generic``: ``integrate.RK4(plant.rhs, 13, plant.post_step).step`` (Python RK4
  driving the compiled derivative), the path a plant with a Python force model takes.

Peer: JSBSim 1.3.3's bundled 737, trimmed cruise, ``fdm.run()`` at the same dt
(bench/jsbsim_peer.py).  JSBSim's step does more physics (aero tables, engines, FCS, WGS84 Earth);
the comparison is the project's speed goal for one vehicle ("at least JSBSim's steps per second"),
not a like-for-like cost.  Prints ``BENCH <name> ours=... peer=... ratio=... unit=steps/s``.
"""

import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from jsbsim_peer import (  # noqa: E402 (bench dir on sys.path first)
    best_steps_per_second,
    jsbsim_steps_per_second,
)

from flight_sim import rigid_body  # noqa: E402 (bench dir on sys.path first)
from flight_sim.integrate import RK4  # noqa: E402 (bench dir on sys.path first)
from flight_sim.plant import ConstantForcePlant  # noqa: E402 (bench dir on sys.path first)

DT_S = 1.0 / 120.0  # JSBSim's default step
DURATION_S = 300.0  # simulated seconds per timed run (36 000 steps)
REPEATS = 3


def _plant_and_state():
    mp = rigid_body.MassProperties(
        1000.0, rigid_body.inertia_tensor(1000.0, 3000.0, 3500.0, ixz=150.0)
    )
    plant = ConstantForcePlant(mp, force_frd=(2000.0, 0.0, -9806.65), moment_frd=(1.0, -2.0, 0.5))
    x = np.zeros(rigid_body.N_STATES)
    x[rigid_body.QUAT] = (1.0, 0.0, 0.0, 0.0)
    x[rigid_body.VEL_FRD] = (60.0, 0.0, 2.0)
    x[rigid_body.OMEGA_FRD] = (0.01, 0.02, -0.01)
    return plant, x


def ours_kernel_steps_per_second():
    plant, x = _plant_and_state()
    n = int(round(DURATION_S / DT_S))
    return best_steps_per_second(plant.step, x, np.zeros(0), DT_S, n, REPEATS)[0]


def ours_generic_steps_per_second():
    plant, x = _plant_and_state()
    n = int(round(DURATION_S / DT_S)) // 4
    stepper = RK4(plant.rhs, rigid_body.N_STATES, plant.post_step)
    return best_steps_per_second(stepper.step, x, np.zeros(0), DT_S, n, REPEATS)[0]


def main():
    peer = max(jsbsim_steps_per_second(DT_S, DURATION_S) for _ in range(REPEATS))
    ours = ours_kernel_steps_per_second()
    generic = ours_generic_steps_per_second()
    print(
        f"BENCH rigid_body_steps ours={ours:.0f} peer={peer:.0f} ratio={ours / peer:.2f} "
        "unit=steps/s"
    )
    print(
        f"BENCH rigid_body_steps_generic ours={generic:.0f} peer={peer:.0f} "
        f"ratio={generic / peer:.2f} "
        f"unit=steps/s"
    )


if __name__ == "__main__":
    main()
