"""NASA NESC atmospheric check cases 1-10 (NASA/TM-2015-218675, Murri et al., 2015) with the
round-Earth rigid body (flight_sim.round_earth) against the participating simulations' data.

Reference: test/data/nesc_atmos_01_10.csv, decimated by tools/nesc_reference.py from the NESC
data files carried in github.com/nasa/simupy-flight@70754e6, NESC_data/Atmospheric_checkcases/
(every 5 s of 0-30 s; Earth-relative NED velocity, geodetic height, latitude, longitude, and the
attitude and body rates where printed).  The case set-ups (vehicles, Earth models, initial
conditions) are those of the report, as the same repository's nesc_test_cases/nesc_caseNN.py state
them; units converted with 1 ft = 0.3048 m and 1 slug = 14.593902937 kg (0.45359237 kg/lb ·
9.80665 m/s² / 0.3048 m/ft).

Criterion (test/nesc_envelope.py): at every sample time, every quantity lies within the
participants' envelope [min, max], widened on each side by 1 % of its width
(``nesc_envelope.ENVELOPE_MARGIN``) and by a floor where the participants agree to their printed
digits (a spread of zero cannot be met by any other arithmetic).  The 1 %: the participants' own
constants differ by more than our distance to the envelope's edge; the cannonballs (cases 9, 10)
sit at its upper edge next to sim 04 because US76's sea-level density from its own constants, P0 /
(R T0) = 1.2249991 kg/m³ = 2.3768908e-3 slug/ft³ (flight_sim.atmosphere; Table I prints the rounded
1.2250 = 2.3768924e-3), is 8.6e-7 below sim 04's 2.3768928e-3 (sims 01, 05: 2.3769e-3), which lifts
the apogee by 3.6e-3 ft of an envelope 4.3 ft wide; with sim 04's density the distance is 2e-4 ft.
docs/nesc_check_cases.md gives the margins.
"""

import dataclasses
from collections import defaultdict

import numpy as np
import pytest

from flight_sim import earth, gravity, rigid_body, round_earth
from nesc_envelope import DATA_DIR, FT_M, columns, outside
from nesc_envelope import reference as read_reference

SLUG_KG = 0.45359237 * 9.80665 / 0.3048
SLUGFT2_KGM2 = SLUG_KG * FT_M**2
DATA = DATA_DIR / "nesc_atmos_01_10.csv"
DT_S = 0.01
TIMES_S = (0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0)

#: (column of the data: our value from RoundEarthOutputs in the data's unit, floor of the envelope)
#: Floors: the last printed digit of the participants that print the fewest (sim 02: 1e-5 ft,
#: 1e-7 deg, 1e-6 ft/s) or a round-off floor far below any physical effect.
TRANSLATION = columns(
    {
        "altitudeMsl_ft": 1e-4,
        "latitude_deg": 1e-9,
        "longitude_deg": 1e-9,
        "feVelocity_ft_s_X": 1e-6,
        "feVelocity_ft_s_Y": 1e-6,
        "feVelocity_ft_s_Z": 1e-6,
    }
)
ROTATION = columns(
    {
        "eulerAngle_deg_Roll": 1e-6,
        "eulerAngle_deg_Pitch": 1e-6,
        "eulerAngle_deg_Yaw": 1e-6,
        "bodyAngularRateWrtEi_deg_s_Roll": 1e-6,
        "bodyAngularRateWrtEi_deg_s_Pitch": 1e-6,
        "bodyAngularRateWrtEi_deg_s_Yaw": 1e-6,
    }
)


def reference():
    """{case: {column: {time: {sim: value}}}} from the decimated data."""
    return read_reference(DATA)


def sphere_mass():
    return rigid_body.MassProperties(1.0 * SLUG_KG, np.eye(3) * 3.6 * SLUGFT2_KGM2)


def brick_mass():
    j = np.diag([0.001894220, 0.006211019, 0.007194665]) * SLUGFT2_KGM2
    return rigid_body.MassProperties(0.155404754 * SLUG_KG, j)


SPHERE_DRAG = round_earth.DragAndDamping(cd_nd=0.1, area_m2=0.1963495 * FT_M**2)
BRICK_DAMPING = round_earth.DragAndDamping(
    area_m2=0.22222 * FT_M**2,
    span_m=FT_M / 3.0,
    chord_m=2.0 * FT_M / 3.0,
    clp_nd=-1.0,
    cmq_nd=-1.0,
    cnr_nd=-1.0,
)
#: Cases 4 and 5: a sphere of the report's radius 20 902 255.199 ft (6 371 007.18 m) with
#: inverse-square gravitation.
ROUND = earth.sphere(20_902_255.199 * FT_M)
H0_M = 30_000.0 * FT_M
BRICK_RATES = np.radians([10.0, 20.0, 30.0])


def shear_wind(h_m):
    """Case 8: wind toward the east, 70 ft/s at 30 000 ft to -20 ft/s at 0 ft, linear in h."""
    return np.array([0.0, (-20.0 + 90.0 * h_m / H0_M) * FT_M, 0.0])


def setup(case):
    """(body, x0, columns compared) of one case."""
    wgs = {"ellipsoid": earth.WGS84, "gravitation": gravity.J2Gravitation()}
    drop = round_earth.state_from_geodetic(0.0, 0.0, H0_M)
    if case == 1:
        return round_earth.RoundEarthBody(sphere_mass(), **wgs), drop, TRANSLATION
    if case in (2, 3):
        loads = BRICK_DAMPING if case == 3 else round_earth.NoLoads()
        x0 = round_earth.state_from_geodetic(0.0, 0.0, H0_M, omega_frd_radps=BRICK_RATES)
        body = round_earth.RoundEarthBody(brick_mass(), loads, **wgs)
        return body, x0, {**TRANSLATION, **ROTATION}
    if case in (4, 5):
        body = round_earth.RoundEarthBody(
            sphere_mass(),
            SPHERE_DRAG,
            ellipsoid=ROUND,
            gravitation=gravity.InverseSquareGravitation(),
            omega_radps=0.0 if case == 4 else earth.WGS84_OMEGA_RADPS,
        )
        return body, round_earth.state_from_geodetic(0.0, 0.0, H0_M, ellipsoid=ROUND), TRANSLATION
    if case in (6, 7, 8):
        wind = {
            6: round_earth.calm,
            7: lambda h: np.array([0.0, 20.0 * FT_M, 0.0]),
            8: shear_wind,
        }[case]
        body = round_earth.RoundEarthBody(sphere_mass(), SPHERE_DRAG, wind_ned_mps=wind, **wgs)
        return body, drop, TRANSLATION
    # 9: eastward, 10: northward cannonball, 1000 ft/s up and 1000 ft/s along, from h = 0.
    v = (0.0, 1000.0 * FT_M, -1000.0 * FT_M) if case == 9 else (1000.0 * FT_M, 0.0, -1000.0 * FT_M)
    x0 = round_earth.state_from_geodetic(0.0, 0.0, 0.0, v_ned_mps=v)
    return round_earth.RoundEarthBody(sphere_mass(), SPHERE_DRAG, **wgs), x0, TRANSLATION


def run(case):
    """{column: {time: our value}} over 30 s."""
    body, x, columns = setup(case)
    ours = defaultdict(dict)
    u = np.zeros(0)
    n_per_sample = round(5.0 / DT_S)
    for k, t_sample in enumerate(TIMES_S):
        if k:
            for i in range(n_per_sample):
                body.step(TIMES_S[k - 1] + i * DT_S, x, u, DT_S)
        out = round_earth.outputs(x, body.ellipsoid)
        for name, (value, _) in columns.items():
            ours[name][t_sample] = value(out)
    return ours, columns


def margins(case):
    """[(column, time, ours, lo, hi, floor)] of one case."""
    ref = reference()[case]
    ours, columns = run(case)
    out = []
    for name, (_, floor) in columns.items():
        for t in TIMES_S:
            values = list(ref[name][t].values())
            assert values, f"case {case}: no reference for {name} at {t} s"
            out.append((name, t, ours[name][t], min(values), max(values), floor))
    return out


@pytest.mark.parametrize("case", range(1, 11))
def test_case_within_the_participants_spread(case):
    bad = [
        line
        for name, t, v, lo, hi, floor in margins(case)
        if (line := outside(name, t, v, (lo, hi), floor)) is not None
    ]
    assert not bad, f"NESC case {case}:\n" + "\n".join(bad)


def test_reference_data_are_the_published_ones():
    # A spot check of the decimation against values read by hand from the source files:
    # Atmos_01_sim_04.csv, t = 30 s, altitudeMsl_ft = 15598.9043522; Atmos_09_sim_01.csv, t = 30 s,
    # feVelocity_ft_s_Y = 610.549656587.
    ref = reference()
    assert ref[1]["altitudeMsl_ft"][30.0]["04"] == 15598.9043522
    assert ref[9]["feVelocity_ft_s_Y"][30.0]["01"] == 610.549656587
    assert sorted(ref) == list(range(1, 11))


def test_constant_gravity_fails_case_1():
    # The criterion can tell: the flat-Earth g0 = 9.80665 m/s² (here pointed at the centre
    # of the same rotating WGS-84 Earth) leaves the participants' 0.0021 ft envelope by 27 ft
    # at 30 s (issue 14: 77 ft over the flat Earth).
    body, x, _ = setup(1)
    body = dataclasses.replace(body, gravitation=gravity.ConstantGravitation())
    u = np.zeros(0)
    for i in range(round(30.0 / DT_S)):
        body.step(i * DT_S, x, u, DT_S)
    h_ft = round_earth.outputs(x).h_m / FT_M
    values = reference()[1]["altitudeMsl_ft"][30.0].values()
    assert min(values) - h_ft > 10.0
