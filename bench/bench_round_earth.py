"""Benchmark: the cost of the round-Earth step (issue 14) against today's flat-Earth step.

Ours: :class:`flight_sim.round_earth.RoundEarthBody` over the rotating WGS-84 Earth with J2
gravitation and the NESC sphere's drag in US76 air (geodetic height every stage), one Python call
per step; the Python right-hand side driven by :class:`flight_sim.integrate.RK4`.

Peers, the same rigid body on the flat Earth with constant g
(:class:`flight_sim.plant.ConstantForcePlant`): ``round_earth_vs_flat_compiled``, its compiled
whole-step kernel (what the simulator runs today); ``round_earth_vs_flat_generic``,
``integrate.RK4(plant.rhs, 13, plant.post_step)``, the path of a plant with a Python force model.
``round_earth_step``: the simulator's round-Earth step, the 747
(``config/vehicles/b747_cruise.yaml``, trimmed) as :class:`flight_sim.round_earth_plant.
RoundEarthPlant` over the rotating WGS-84 Earth with J2 (one compiled call per step:
``round_earth_kernels.re_sd_rk4_step``), against the same 747's flat compiled step
(``FixedWingPlant.step``), both per Python call; ``round_earth_step_f16``: the F-16 (table model,
Python right-hand side) the same way against its flat step.  The runs alternate (flat, round,
REPEATS times) so both see the same load; each figure is the best of its runs.

Prints ``BENCH <name> ours=... peer=... ratio=... unit=steps/s``.
"""

import math
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from bench_rigid_body import (  # noqa: E402 (bench dir on sys.path first)
    ours_generic_steps_per_second,
    ours_kernel_steps_per_second,
)
from jsbsim_peer import best_steps_per_second  # noqa: E402 (bench dir on sys.path first)

from flight_sim import rigid_body, round_earth  # noqa: E402 (bench dir on sys.path first)
from flight_sim.earth_declarations import EarthSettings  # noqa: E402
from flight_sim.initial_condition import InitialCondition  # noqa: E402
from flight_sim.round_earth_plant import RoundEarthPlant  # noqa: E402
from flight_sim.vehicle import load_vehicle  # noqa: E402

DT_S = 1.0 / 120.0
N_STEPS = 3_000
REPEATS = 3


def round_earth_steps_per_second():
    mp = rigid_body.MassProperties(14.59, np.eye(3) * 0.45)
    body = round_earth.RoundEarthBody(mp, round_earth.DragAndDamping(cd_nd=0.1, area_m2=0.018))
    x0 = round_earth.state_from_geodetic(
        math.radians(37.0), math.radians(-122.0), 9_000.0, v_ned_mps=(200.0, 10.0, 0.0)
    )
    # 25 s of flight from 9 km each time
    return best_steps_per_second(body.step, x0, np.zeros(0), DT_S, N_STEPS, REPEATS)[0]


def _plant_steps_per_second(plant, n_steps):
    x0, u = plant.initial_state_and_inputs(InitialCondition())
    dt = 0.01
    plant.step(0.0, x0.copy(), u, dt)  # compile / load the kernels outside the timing
    x = x0.copy()
    t, t0 = 0.0, time.perf_counter()
    for _ in range(n_steps):
        plant.step(t, x, u, dt)
        t += dt
    assert np.all(np.isfinite(x))
    return n_steps / (time.perf_counter() - t0)


def vehicle_round_vs_flat(vehicle, n_steps):
    """(round-Earth steps/s, flat steps/s) of ``vehicle``, best of REPEATS alternating runs."""
    flat = load_vehicle(vehicle)
    earth = EarthSettings(model="wgs84", origin_lat_rad=math.radians(36.0))
    round_plant = RoundEarthPlant(load_vehicle(vehicle), earth)
    best_round = best_flat = 0.0
    for _ in range(REPEATS):
        best_flat = max(best_flat, _plant_steps_per_second(flat, n_steps))
        best_round = max(best_round, _plant_steps_per_second(round_plant, n_steps))
    return best_round, best_flat


def main():
    ours, peer = vehicle_round_vs_flat("b747_cruise", 20_000)
    print(
        f"BENCH round_earth_step ours={ours:.0f} peer={peer:.0f} ratio={ours / peer:.3f} "
        f"unit=steps/s load={os.getloadavg()[0]:.1f}"
    )
    ours, peer = vehicle_round_vs_flat("f16", 4_000)
    print(
        f"BENCH round_earth_step_f16 ours={ours:.0f} peer={peer:.0f} ratio={ours / peer:.3f} "
        f"unit=steps/s load={os.getloadavg()[0]:.1f}"
    )
    ours = round_earth_steps_per_second()
    flat = ours_kernel_steps_per_second()
    generic = ours_generic_steps_per_second()
    print(
        f"BENCH round_earth_vs_flat_compiled ours={ours:.0f} peer={flat:.0f} "
        f"ratio={ours / flat:.4f} unit=steps/s"
    )
    print(
        f"BENCH round_earth_vs_flat_generic ours={ours:.0f} peer={generic:.0f} "
        f"ratio={ours / generic:.3f} unit=steps/s"
    )


if __name__ == "__main__":
    main()
