"""Benchmark: every linear aero form on the compiled path (docs/aero_forms.md, issue 13).

The 747 of Etkin entered in each form (the vehicle files of test/unit/test_aero_forms.py:
nondimensional C_x/C_z stability axes, dimensional SI in body axes at α0 = 11° with u̇/ẇ
derivatives, the shipped ``b747_etkin_dimensional.yaml``), trimmed at its reference condition, one
Python call of ``plant.step`` per step (as bench_fixed_wing.py does for ``b747_cruise``), against
JSBSim 1.3.3's 737 ``fdm.run()`` at the same dt (bench/jsbsim_peer.py).  Prints
``BENCH aero_form_<name>_steps ours=... peer=... ratio=... unit=steps/s``.
"""

import copy
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "test", "unit"))

from jsbsim_peer import best_steps_per_second, jsbsim_steps_per_second  # noqa: E402

import test_aero_forms as forms  # noqa: E402 (the forms' vehicle data)
from flight_sim.config import ConfigReader  # noqa: E402
from flight_sim.fixed_wing_file import load  # noqa: E402
from flight_sim.trim import trim  # noqa: E402
from flight_sim.vehicle import load_vehicle  # noqa: E402

DT_S = 1.0 / 120.0
DURATION_S = 100.0
REPEATS = 3


def _vehicles():
    body_force = forms._form(
        "nondimensional",
        forms.LON_ND,
        forms.LAT_ND,
        style="body_force",
        reference=forms.REF_SI,
        **forms.GEOM_SI,
    )
    accel = {**forms.LON_SI, "X_udot": 500.0, "Z_udot": 800.0, "M_udot": -3000.0}
    ref = {
        "airspeed_mps": forms.V0,
        "altitude_m": 12192.0,
        "alpha_deg": 11.0,
        "gamma_deg": -10.0,
        "throttle": 0.1,
    }
    body = forms._form(
        "dimensional", accel, forms.LAT_SI, axes="body", units="SI", reference=ref, **forms.GEOM_SI
    )
    yield "nondim_body_force", load(ConfigReader(copy.deepcopy(forms._vehicle(body_force)), "b"))
    yield "dimensional_body_accel", load(ConfigReader(copy.deepcopy(forms._vehicle(body)), "b"))
    yield "b747_etkin_dimensional", load_vehicle("b747_etkin_dimensional")


def _steps_per_second(plant):
    assert plant.has_compiled_step
    point = trim(plant)
    x0, u = np.array(point.state), np.array(point.controls)
    u[0] += 0.002
    n = int(round(DURATION_S / DT_S))
    best, x = best_steps_per_second(plant.step, x0, u, DT_S, n, REPEATS)
    assert np.all(np.isfinite(x)) and math.isfinite(best)
    return best


def main():
    peer = max(jsbsim_steps_per_second(DT_S, DURATION_S) for _ in range(REPEATS))
    for name, plant in _vehicles():
        ours = _steps_per_second(plant)
        print(
            f"BENCH aero_form_{name}_steps ours={ours:.0f} peer={peer:.0f} "
            f"ratio={ours / peer:.2f} unit=steps/s"
        )


if __name__ == "__main__":
    main()
