"""Benchmark: the cost of one continuous-turbulence step against one calm, flat-Earth 747 step.

Ours, each per integration step at dt = 1/100 s (the shipped scenarios' rate), von Karman
(11 filter states, the larger of the two forms) and Dryden (8), moderate, 747 span, 250 m/s:

* ``turbulence_<model>_api``: ``TurbulenceField.sample(t, h, V)`` once per step, the pure-Python
  API a ``Plant.wind_ned_mps(t)``-style hook would call (noise drawn in blocks, one compiled
  ``turbulence_step`` per sample);
* ``turbulence_<model>_kernel``: one Python call of the compiled ``turbulence_step`` with a noise
  row drawn in blocks: the floor of any per-step Python caller;
* ``turbulence_<model>_compiled``: per sample inside ``TurbulenceField.run`` (noise drawing
  included): what the step costs on a compiled path.

Peer: the calm 747 (``config/vehicles/b747_cruise.yaml``, trimmed), ``plant.step`` per Python
call, as bench_fixed_wing.py.  ratio = ours / peer in steps per second: the turbulence step takes
1 / ratio of a 747 step.  The machine is shared: the runs alternate (calm, then each turbulence
form, REPEATS times) so that they see the same load, each figure is the best of its runs, and the
load averages before and after are printed.

Prints ``BENCH <name> ours=<steps/s> peer=<747 steps/s> ratio=... unit=steps/s load=<1-min>``.
"""

import os
import time

import numpy as np

from flight_sim.constants import FT_M
from flight_sim.environment.turbulence import TurbulenceField, turbulence_step
from flight_sim.trim import trim
from flight_sim.vehicle import load_vehicle

DT_S = 0.01
N_STEPS = 20_000
REPEATS = 5
WINGSPAN_M = 195.68 * FT_M
ALTITUDE_M = 20_000 * FT_M
AIRSPEED_MPS = 250.0


def calm_747() -> float:
    plant = load_vehicle("b747_cruise")
    point = trim(plant)
    x0 = np.array(point.state)
    u = np.array(point.controls)
    u[0] += 0.002
    step = plant.step
    x = x0.copy()
    step(0.0, x, u, DT_S)  # compile / load from cache outside the timing
    x = x0.copy()
    t, t0 = 0.0, time.perf_counter()
    for _ in range(N_STEPS):
        step(t, x, u, DT_S)
        t += DT_S
    rate = N_STEPS / (time.perf_counter() - t0)
    assert np.all(np.isfinite(x))
    return rate


def turbulence_api(model: str) -> float:
    field = TurbulenceField(model, WINGSPAN_M, DT_S, seed=1, severity="moderate")
    field.sample(0.0, ALTITUDE_M, AIRSPEED_MPS)
    sample = field.sample
    t0 = time.perf_counter()
    for k in range(1, N_STEPS + 1):
        sample(k * DT_S, ALTITUDE_M, AIRSPEED_MPS)
    return N_STEPS / (time.perf_counter() - t0)


def turbulence_kernel(model: str) -> float:
    field = TurbulenceField(model, WINGSPAN_M, DT_S, seed=1, severity="moderate")
    field.sample(0.0, ALTITUDE_M, AIRSPEED_MPS)
    f = field.filters
    rng = np.random.default_rng(1)
    x, y, work = field.x.copy(), np.zeros(6), np.zeros(f.n_states)
    block = 256
    t0 = time.perf_counter()
    n_blocks = N_STEPS // block
    for _ in range(n_blocks):
        z = rng.standard_normal((block, f.n_states))
        for k in range(block):
            turbulence_step(x, f.phi, f.gain, z[k], f.c, y, work)
    return n_blocks * block / (time.perf_counter() - t0)


def turbulence_compiled(model: str) -> float:
    field = TurbulenceField(model, WINGSPAN_M, DT_S, seed=1, severity="moderate")
    field.run(10, ALTITUDE_M, AIRSPEED_MPS)
    n = 10 * N_STEPS
    t0 = time.perf_counter()
    field.run(n, ALTITUDE_M, AIRSPEED_MPS)
    return n / (time.perf_counter() - t0)


def main() -> None:
    load_before = os.getloadavg()[0]
    best: dict[str, float] = {}
    cases = {"calm_747": calm_747}
    for model in ("von_karman", "dryden"):
        cases[f"turbulence_{model}_api"] = lambda m=model: turbulence_api(m)
        cases[f"turbulence_{model}_kernel"] = lambda m=model: turbulence_kernel(m)
        cases[f"turbulence_{model}_compiled"] = lambda m=model: turbulence_compiled(m)
    for _ in range(REPEATS):
        for name, fn in cases.items():
            best[name] = max(best.get(name, 0.0), fn())
    load_after = os.getloadavg()[0]
    peer = best.pop("calm_747")
    load = f"{load_before:.1f}-{load_after:.1f}"
    for name, ours in best.items():
        print(
            f"BENCH {name} ours={ours:.0f} peer={peer:.0f} ratio={ours / peer:.2f} "
            f"unit=steps/s load={load}"
        )


if __name__ == "__main__":
    main()
