"""Benchmark: steps per second of the full nonlinear b747_cruise model vs JSBSim's 737 at the same
dt.

Ours: ``config/vehicles/b747_cruise.yaml`` trimmed in cruise, one Python call per step as a
simulator does, complete model per step (US76/override air data, stability-derivative aerodynamics
with the exact α̇ solve, throttle thrust, 6-DOF rigid body, RK4 with four derivative evaluations):

* ``fixed_wing_b747_steps``: ``plant.step(t, x, u, dt)`` — the compiled whole-step kernel;
* ``fixed_wing_b747_steps_generic``: ``integrate.RK4(plant.rhs, 13, plant.post_step).step`` —
  Python RK4 over the compiled derivative (the path of the generic simulator core).

Peer: JSBSim 1.3.3's bundled 737, trimmed cruise, ``fdm.run()`` at the same dt
(bench/jsbsim_peer.py).  Prints ``BENCH <name> ours=... peer=... ratio=... unit=steps/s``.
"""

import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from jsbsim_peer import (  # noqa: E402 (bench dir on sys.path first)
    best_steps_per_second,
    jsbsim_steps_per_second,
)

from flight_sim.integrate import RK4  # noqa: E402 (bench dir on sys.path first)
from flight_sim.trim import trim  # noqa: E402 (bench dir on sys.path first)
from flight_sim.vehicle import load_vehicle  # noqa: E402 (bench dir on sys.path first)

DT_S = 1.0 / 120.0  # JSBSim's default step
DURATION_S = 200.0  # simulated seconds per timed run (24 000 steps)
REPEATS = 3


def _setup():
    plant = load_vehicle("b747_cruise")
    point = trim(plant)
    x = np.array(point.state)
    u = np.array(point.controls)
    u[0] += 0.002  # a small elevator offset so the run is not a fixed point
    return plant, x, u


def ours_steps_per_second():
    plant, x0, u = _setup()
    n = int(round(DURATION_S / DT_S))
    best, x = best_steps_per_second(plant.step, x0, u, DT_S, n, REPEATS)
    assert np.all(np.isfinite(x))
    return best


def ours_generic_steps_per_second():
    plant, x0, u = _setup()
    stepper = RK4(plant.rhs, 13, plant.post_step)
    n = int(round(DURATION_S / DT_S)) // 4
    return best_steps_per_second(stepper.step, x0, u, DT_S, n, REPEATS)[0]


def main():
    peer = max(jsbsim_steps_per_second(DT_S, DURATION_S) for _ in range(REPEATS))
    ours = ours_steps_per_second()
    generic = ours_generic_steps_per_second()
    print(
        f"BENCH fixed_wing_b747_steps ours={ours:.0f} peer={peer:.0f} ratio={ours / peer:.2f} "
        "unit=steps/s"
    )
    print(
        f"BENCH fixed_wing_b747_steps_generic ours={generic:.0f} peer={peer:.0f} "
        f"ratio={generic / peer:.2f} "
        f"unit=steps/s"
    )


if __name__ == "__main__":
    main()
