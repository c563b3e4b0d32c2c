"""NASA NESC atmospheric check case 11 (NASA/TM-2015-218675): the trimmed, unaugmented subsonic
F-16 flying 180 s across the rotating WGS-84 Earth, with our F-16 (config/vehicles/f16.yaml,
Stevens & Lewis's low-fidelity data from NASA TP-1538) as a round-Earth plant
(flight_sim.round_earth_plant), against the participating simulations' data.

Reference: test/data/nesc_atmos_11.csv, decimated by tools/nesc_reference.py from the NESC data
files in github.com/nasa/simupy-flight@70754e6 (sims 02, 04, 05; every 20 s of 0-180 s).  The
set-up is the case's (simupy-flight nesc_test_cases/nesc_case11.py): 10,013 ft above the ellipsoid
at 36.01916667° N, 75.67444444° W (KFFA), V_N = V_E = 400 ft/s (335.15 KTAS), heading 45°, wings
level, still air, US76, J2 gravitation; the NESC F-16's CG at 25 % MAC (ours moved there from the
file's 35 % by the aero model's CG transfer, ``TableAeroModel.with_cg``) and US76 in place of the
book's own atmosphere; trimmed on the round Earth (flight_sim.round_earth_trim) for θ, elevator
and throttle, aileron and rudder zero; controls held; RK4 at dt = 0.02 s.  Nothing of the
aerodynamic data is changed.

Criterion (as test_nesc_check_cases.py): at every sample every compared quantity lies within the
participants' envelope [min, max], widened by 1 % of its width on each side and by the floor of
their printed digits.  The pitch attitude is the exception, by a model difference: our F-16 data
trim 5e-4 deg higher in θ than the NESC F-16 of sims 04 and 05 (2.63945° against 2.63873° and
2.63893° at t = 0), and where sim 02's pitch oscillation swings below sims 04 and 05 (60 s), so
that their θ is the envelope's top, ours lies 5.4e-4 deg above it; θ is therefore held to the
envelope widened by the trim difference, 1e-3 deg (:data:`PITCH_MODEL_ALLOWANCE_DEG`).
Measured (docs/nesc_check_cases.md): 108 of 120 values inside the bare envelope, 11 more within
the 1 % margin, θ at 60 s 5.4e-4 deg above it; against sims 04 and 05 (which agree with each
other to 0.15 ft and 1.1e-6 deg at 180 s) ours is within 0.15 ft, 3.8e-6 deg of latitude,
1.7e-5 deg of longitude and 5e-3 deg of yaw at 180 s.
"""

import math
from collections import defaultdict

import numpy as np
import pytest

from flight_sim import round_earth
from flight_sim.earth_declarations import EarthSettings
from flight_sim.fixed_wing import FixedWingPlant
from flight_sim.round_earth_plant import RoundEarthPlant
from flight_sim.round_earth_trim import trim_level
from flight_sim.vehicle import load_vehicle
from nesc_envelope import DATA_DIR, FT_M, VALUE, columns, outside
from nesc_envelope import reference as read_reference

DATA = DATA_DIR / "nesc_atmos_11.csv"
DT_S = 0.02
TIMES_S = tuple(20.0 * k for k in range(10))
#: θ: the trim difference of the two F-16 data sets (module docstring) [deg]
PITCH_MODEL_ALLOWANCE_DEG = 1e-3
LAT0_DEG, LON0_DEG, H0_FT = 36.01916667, -75.67444444, 10_013.0

#: column -> (our value (nesc_envelope.VALUE) in the data's unit, floor of the envelope: 1e-4 ft of
#: altitude, 1e-6 for every other column): the floors cover the last printed digit of sim 02 (the
#: fewest digits: 1e-5 ft, 1e-6 deg of latitude (its t = 0 row), 1e-7 ft/s, 1e-9 deg, 1e-16 deg/s)
COLUMNS = columns({**dict.fromkeys(VALUE, 1e-6), "altitudeMsl_ft": 1e-4})


def reference():
    """{column: {time: {sim: value}}} of case 11."""
    return read_reference(DATA)[11]


def nesc_f16():
    """Our F-16 in the case's configuration: CG at 25 % MAC, US76 (module docstring)."""
    f = load_vehicle("f16")
    cbar_m = 11.32 * FT_M
    return FixedWingPlant(
        name="f16_nesc_case11",
        mass_props=f.mass_props,
        aero=f.aero.with_cg(f.aero.x_ref_m + 0.10 * cbar_m),  # 35 % -> 25 % MAC: 0.10 c̄ forward
        propulsion=f.propulsion,
        actuators=f.actuators,
        validity=f.validity,
        g_mps2=f.g_mps2,
        nominal=f.nominal,
        source=f.source,
        atmosphere_model=None,
        engine_momentum_x_kgm2ps=f.engine_momentum_x_kgm2ps,
    )


@pytest.fixture(scope="module")
def case11():
    earth = EarthSettings(
        model="wgs84", origin_lat_rad=math.radians(LAT0_DEG), origin_lon_rad=math.radians(LON0_DEG)
    )
    plant = RoundEarthPlant(nesc_f16(), earth)
    tr = trim_level(plant, H0_FT * FT_M, np.array([400.0, 400.0, 0.0]) * FT_M, math.radians(45.0))
    x, u = tr.state.copy(), tr.inputs
    ours = defaultdict(dict)
    k_per_sample = round(20.0 / DT_S)
    for k, t in enumerate(TIMES_S):
        if k:
            for i in range(k_per_sample):
                plant.step(TIMES_S[k - 1] + i * DT_S, x, u, DT_S)
            assert plant.check_validity(x).ok
        out = round_earth.outputs(plant.ecef_state(x))
        for name, (value, _) in COLUMNS.items():
            ours[name][t] = value(out)
    return tr, ours


def test_case_11_within_the_participants_spread(case11):
    _, ours = case11
    ref = reference()
    bad = []
    for name, (_, floor) in COLUMNS.items():
        for t in TIMES_S:
            values = list(ref[name][t].values())
            assert len(values) == 3, (name, t)
            allowance = PITCH_MODEL_ALLOWANCE_DEG if name == "eulerAngle_deg_Pitch" else 0.0
            line = outside(name, t, ours[name][t], values, floor, allowance)
            if line is not None:
                bad.append(line)
    assert not bad, "NESC case 11:\n" + "\n".join(bad)


def test_case_11_trim_and_track_agree_with_sims_04_and_05(case11):
    # sims 04 and 05 agree with each other to 0.15 ft, 1.1e-6 deg and 3e-3 deg of yaw at 180 s;
    # sim 02 (trimmed 0.004 deg higher in pitch and 0.17 deg in roll at t = 0) climbs 45 ft.
    tr, ours = case11
    ref = reference()
    assert math.degrees(tr.theta_rad) == pytest.approx(
        ref["eulerAngle_deg_Pitch"][0.0]["05"], abs=PITCH_MODEL_ALLOWANCE_DEG
    )  # the two F-16 data sets trim within 1e-3 deg of each other here (measured 5.3e-4)
    for name, tol in (
        ("altitudeMsl_ft", 0.5),  # measured 0.15 ft from sim 04, 3e-3 ft from 05 at 180 s
        ("latitude_deg", 1e-5),  # measured 3.8e-6 deg (0.4 m)
        ("longitude_deg", 5e-5),  # measured 1.7e-5 (04), 3.2e-6 (05); 05 and 04: 1.3e-5
        ("eulerAngle_deg_Yaw", 0.02),  # measured 5e-3 deg
        ("eulerAngle_deg_Roll", 0.005),  # measured 4.6e-4 deg
        ("eulerAngle_deg_Pitch", 0.002),  # measured 5.3e-4 deg (the trim difference)
    ):
        for sim in ("04", "05"):
            assert ours[name][180.0] == pytest.approx(ref[name][180.0][sim], abs=tol), (name, sim)
