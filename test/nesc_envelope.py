"""The criterion of the NASA NESC atmospheric check cases (NASA/TM-2015-218675), shared by
test/unit/test_nesc_check_cases.py (cases 1-10) and test/slow/test_nesc_f16_cases.py (the F-16):
the decimated participants' data (test/data/nesc_atmos_*.csv, made by tools/nesc_reference.py),
our value of each of their columns, and the envelope test.

Criterion: at a sample time a quantity of ours lies within the participants' envelope [min, max],
widened on each side by :data:`ENVELOPE_MARGIN` of its width and by a floor where the participants
agree to their printed digits (a spread of zero cannot be met by any other arithmetic); each test
module states its floors and why.
"""

import csv
import math
from collections import defaultdict
from pathlib import Path

FT_M = 0.3048  # international foot [m]
DATA_DIR = Path(__file__).resolve().parent / "data"
#: Widening of the participants' envelope on each side, as a fraction of its width.
ENVELOPE_MARGIN = 0.01

#: column of the data -> our value in the data's unit, from flight_sim.round_earth.outputs(...)
#: (``RoundEarthOutputs``: geodetic h [m], lat/lon [rad], Earth-relative NED velocity [m/s], Euler
#: angles [rad], body rates relative to the inertial frame, FRD [rad/s])
VALUE = {
    "altitudeMsl_ft": lambda o: o.h_m / FT_M,
    "latitude_deg": lambda o: math.degrees(o.lat_rad),
    "longitude_deg": lambda o: math.degrees(o.lon_rad),
    "feVelocity_ft_s_X": lambda o: o.v_ned_mps[0] / FT_M,
    "feVelocity_ft_s_Y": lambda o: o.v_ned_mps[1] / FT_M,
    "feVelocity_ft_s_Z": lambda o: o.v_ned_mps[2] / FT_M,
    "eulerAngle_deg_Roll": lambda o: math.degrees(o.euler_rad[0]),
    "eulerAngle_deg_Pitch": lambda o: math.degrees(o.euler_rad[1]),
    "eulerAngle_deg_Yaw": lambda o: math.degrees(o.euler_rad[2]),
    "bodyAngularRateWrtEi_deg_s_Roll": lambda o: math.degrees(o.omega_frd_radps[0]),
    "bodyAngularRateWrtEi_deg_s_Pitch": lambda o: math.degrees(o.omega_frd_radps[1]),
    "bodyAngularRateWrtEi_deg_s_Yaw": lambda o: math.degrees(o.omega_frd_radps[2]),
}


def columns(floors):
    """{column: (our value, floor)} for ``floors`` = {column: floor of the envelope, data unit}."""
    return {name: (VALUE[name], floor) for name, floor in floors.items()}


def reference(path):
    """{case: {column: {time [s]: {sim: value}}}} of a decimated data file (printed cells only)."""
    out = defaultdict(lambda: defaultdict(lambda: defaultdict(dict)))
    with Path(path).open() as f:
        for row in csv.DictReader(line for line in f if not line.startswith("#")):
            case, sim, t = int(row["case"]), row["sim"], float(row["time_s"])
            for name, value in row.items():
                if name not in ("case", "sim", "time_s") and value != "":
                    out[case][name][t][sim] = float(value)
    return out


def outside(name, t_s, ours, values, floor, allowance=0.0):
    """One line naming ``name`` at ``t_s`` when ``ours`` lies outside the participants' ``values``
    widened by ``floor``, :data:`ENVELOPE_MARGIN` of their spread and ``allowance`` on each side
    (module docstring); ``None`` inside."""
    lo, hi = min(values), max(values)
    widen = floor + ENVELOPE_MARGIN * (hi - lo) + allowance
    if lo - widen <= ours <= hi + widen:
        return None
    return f"{name} at {t_s:g} s: ours {ours:.10g}, participants [{lo:.10g}, {hi:.10g}]"
