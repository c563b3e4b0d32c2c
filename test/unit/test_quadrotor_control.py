"""Quadrotor autopilot: pole placement, LQR, nonlinear closed loop (issue 4; seed 001 "Control
law").
Size: the design, allocation and closed-loop cases share ``simulate``, ``settling_time`` and the
``minidrone`` fixture.

References: seed 001's gain formulas k1 = 2ζω_n I_x, k2 = ω_n² I_x, k4 = 1/T_y = 0.2 and its
closed-loop A − BK; the seed's settling estimates 4.6/(ζω_n) (inner) and ≈ 5 T (outer); LQR
optimality (x0ᵀ P x0 is the least quadratic cost of any stabilising state feedback, Kalman 1960)
with P checked against scipy's Riccati solver; the static force balance of a hovering vehicle in a
steady wind.  Simulations: RK4 at 200-500 Hz on the full nonlinear 17-state plant with motor lag.
"""

import math

import control
import numpy as np
import pytest
import scipy.linalg

from flight_control import quadrotor as fq
from flight_sim import quadrotor_linear as ql
from flight_sim.config import ConfigError
from flight_sim.constants import G0_MPS2
from flight_sim.integrate import RK4
from flight_sim.vehicle import load_vehicle

VEHICLES = ("minidrone", "crazyflie", "x500")


def simulate(plant, ctl, x0, setpoint, t_end_s, dt_s, attitude=False):
    """Closed loop; returns (t (n,), X (n, 17), U (n, 4)) sampled after every step."""
    x = x0.copy()
    rk = RK4(plant.rhs, x.size, plant.post_step)
    n = int(round(t_end_s / dt_s))
    ts, xs, us = np.empty(n), np.empty((n, x.size)), np.empty((n, 4))
    step = ctl.step_attitude if attitude else ctl.step
    t = 0.0
    for k in range(n):
        u = step(t, x, setpoint)
        rk.step(t, x, u, dt_s)
        t += dt_s
        ts[k], xs[k], us[k] = t, x, u
    return ts, xs, us


def euler(xs):
    return np.array([fq.attitude_and_ned_velocity_scalar(*row[3:10])[:3] for row in xs])


def settling_time(t, y, final, band):
    """First time after which |y − final| stays within ``band``."""
    outside = np.nonzero(np.abs(y - final) > band)[0]
    return t[0] if outside.size == 0 else t[min(outside[-1] + 1, t.size - 1)]


@pytest.fixture(scope="module")
def minidrone():
    return fq.controller_from_files("minidrone")


# ------------------------------------------------------------------------------------------ design
def test_pole_placement_gains_are_the_seeds_formulas(minidrone):
    plant, ctl, rep = minidrone
    spec = fq.load_gains("quad_minidrone").pole_placement
    ix = 7e-5  # seed 001
    zeta, wn = spec.attitude.zeta, spec.attitude.omega_n_radps
    k1, k2, k4 = (
        2 * zeta * wn * ix,
        wn**2 * ix,
        0.2,
    )  # seed: k1 = 2ζω_n I_x, k2 = ω_n² I_x, k4 = 1/5 s
    k3 = k2 / (G0_MPS2 * spec.velocity_time_constant_s)
    np.testing.assert_allclose(rep.gains.k_lat, [k3 * k4, k3, k2, k1], rtol=1e-12)
    np.testing.assert_allclose(
        rep.gains.k_lon, [-k3 * k4, -k3, k2, k1], rtol=1e-12
    )  # I_y = I_x here


def test_closed_loop_eigenvalues_equal_designed_poles(minidrone):
    plant, ctl, rep = minidrone
    spec = fq.load_gains("quad_minidrone").pole_placement
    zeta, wn = spec.attitude.zeta, spec.attitude.omega_n_radps
    target = -zeta * wn + 1j * wn * math.sqrt(1 - zeta**2) * np.array(
        [-1, 1]
    )  # seed: −ζω_n ± iω_n√(1−ζ²)
    np.testing.assert_allclose(rep.attitude_poles_roll, target, rtol=1e-9)
    np.testing.assert_allclose(rep.attitude_poles_pitch, target, rtol=1e-9)
    for name in ("vertical", "spin"):
        loop = rep.loop(name)
        # the hover model is a central-difference Jacobian: B good to ~1e-8 relative
        np.testing.assert_allclose(loop.closed_loop_poles, loop.designed_poles, rtol=1e-7)
    # Full lateral loop: the seed's A_cl; its eigenvalues are the roots of
    # s⁴ + (k1/I)s³ + (k2/I)s² + (g k3/I)s + g k3 k4/I (expanding det(sI − A_cl) by hand).
    k3k4, k3, k2, k1 = rep.gains.k_lat
    ix, g = plant.params.inertia_diag_kgm2[0], plant.params.g_mps2
    a_cl = np.array(
        [[0, 1, 0, 0], [0, 0, g, 0], [0, 0, 0, 1], [-k3k4 / ix, -k3 / ix, -k2 / ix, -k1 / ix]]
    )
    np.testing.assert_allclose(rep.loop("lateral").A_cl, a_cl, rtol=1e-8, atol=1e-6)
    roots = fq.sort_poles(np.roots([1, k1 / ix, k2 / ix, g * k3 / ix, g * k3k4 / ix]))
    np.testing.assert_allclose(rep.loop("lateral").closed_loop_poles, roots, rtol=1e-7)
    # The separated design is approximate: the slow pole lies near −1/T (within 20 %), all stable.
    slow = rep.loop("lateral").closed_loop_poles.real.max()
    assert slow == pytest.approx(-1.0 / spec.position_time_constant_s, rel=0.2)
    for loop in rep.loops:
        assert np.all(loop.closed_loop_poles.real < 0)


@pytest.mark.parametrize("vehicle", VEHICLES)
def test_every_vehicle_design_is_stable_with_both_methods(vehicle):
    for method in fq.METHODS:
        _, _, rep = fq.controller_from_files(vehicle, method=method)
        for loop in rep.loops:
            assert np.all(loop.closed_loop_poles.real < 0), (vehicle, method, loop.name)


def test_lqr_matches_riccati_and_beats_pole_placement_cost(minidrone):
    """LQR (python-control) vs pole placement on the same minidrone hover models."""
    plant, _, pp = minidrone
    gf = fq.load_gains("quad_minidrone")
    lq = fq.design(plant, "lqr", gf.lqr)
    models = ql.hover_models(plant)
    x0 = np.array([1.0, 0.0, 0.0, 0.0])  # 1 m lateral offset
    for name, k_lqr, k_pp in (
        ("lateral", lq.gains.k_lat, pp.gains.k_lat),
        ("longitudinal", lq.gains.k_lon, pp.gains.k_lon),
    ):
        model, w = getattr(models, name), getattr(gf.lqr, name)
        p = scipy.linalg.solve_continuous_are(model.A, model.B, w.Q, w.R)
        np.testing.assert_allclose(k_lqr, (np.linalg.solve(w.R, model.B.T @ p)).ravel(), rtol=1e-6)

        def cost(k, model=model, w=w):  # J = x0ᵀ X x0 with A_clᵀ X + X A_cl + Q + Kᵀ R K = 0
            a_cl = fq.closed_loop(model, k)
            kk = np.asarray(k).reshape(1, -1)
            x = scipy.linalg.solve_continuous_lyapunov(a_cl.T, -(w.Q + kk.T @ w.R @ kk))
            return x0 @ x @ x0

        assert cost(k_lqr) == pytest.approx(x0 @ p @ x0, rel=1e-6)
        assert cost(k_lqr) < cost(k_pp)
    # Both designs' step responses on the linear lateral model settle; LQR (these weights) is
    # faster.
    ts = {}
    for label, k in (("pp", pp.gains.k_lat), ("lqr", lq.gains.k_lat)):
        sys = control.ss(fq.closed_loop(models.lateral, k), np.zeros((4, 1)), np.eye(4), 0)
        t = np.linspace(0.0, 40.0, 8001)
        y = control.initial_response(sys, t, [-1.0, 0, 0, 0]).outputs[0]
        ts[label] = settling_time(t, y, 0.0, 0.01)
    assert ts["lqr"] < ts["pp"]
    assert ts["pp"] == pytest.approx(5.0 * gf.pole_placement.position_time_constant_s, rel=0.2)


# -------------------------------------------------------------------------------------- allocation
def test_allocation_is_the_mixer_inverse_inside_the_limits():
    p = load_vehicle("x500").params
    w = np.array([-p.mass_kg * G0_MPS2, 0.3, -0.2, 0.05])
    np.testing.assert_allclose(fq.allocate(p, w), p.mixer_inv @ w, rtol=1e-12)


def test_allocation_keeps_attitude_first_when_rotors_saturate():
    p = load_vehicle("x500").params
    hi = p.thrust_max_n
    # Full-throttle demand plus a roll moment: collective gives way, roll moment is kept.
    w = np.array([-4.0 * hi, 1.0, 0.0, 0.0])
    f = fq.allocate(p, w)
    achieved = p.mixer @ f
    assert np.all(f <= hi + 1e-12) and np.all(f >= p.thrust_min_n - 1e-12)
    assert achieved[1] == pytest.approx(1.0, rel=1e-12)
    assert achieved[0] > w[0]
    # A large yaw demand on top of hover: yaw is scaled, roll/pitch/thrust kept.
    w = np.array([-p.mass_kg * G0_MPS2, 0.5, -0.5, 50.0])
    achieved = p.mixer @ fq.allocate(p, w)
    np.testing.assert_allclose(achieved[:3], w[:3], rtol=1e-12)
    assert 0.0 <= achieved[3] < w[3]


# --------------------------------------------------------------------------------------- nonlinear
@pytest.mark.parametrize("vehicle", VEHICLES)
def test_hover_holds_position_within_1cm_for_30s(vehicle):
    plant, ctl, _ = fq.controller_from_files(vehicle)
    sp = fq.QuadSetpoint((2.0, -1.0, -5.0), 0.6)
    x0 = plant.initial_state(pos_ned_m=sp.pos_ned_m, euler_rad=(0.0, 0.0, 0.6))
    t, xs, _ = simulate(plant, ctl, x0, sp, 30.0, 0.005)
    err = np.linalg.norm(xs[:, 0:3] - np.array(sp.pos_ned_m), axis=1)
    assert err.max() < 0.01


@pytest.mark.parametrize("vehicle", VEHICLES)
def test_lateral_step_settles_in_the_designed_time(vehicle):
    """1 m step in y: outer loop ≈ 5 T (seed) within 20 %; inner loop ≈ 4.6/(ζω_n) within 20 %."""
    plant, ctl, rep = fq.controller_from_files(vehicle)
    sp = fq.QuadSetpoint((0.0, 1.0, 0.0), 0.0)
    t, xs, _ = simulate(plant, ctl, plant.initial_state(), sp, 40.0, 0.005)
    ts_outer = settling_time(t, xs[:, 1], 1.0, 0.01)
    assert ts_outer == pytest.approx(rep.outer_settling_time_s, rel=0.2)
    assert rep.outer_settling_time_s == 25.0
    assert xs[:, 1].max() < 1.01 and abs(xs[-1, 2]) < 1e-3  # no overshoot, altitude held
    # Inner loop: 20° initial bank under attitude hold, roll within 1 % of 20° (0.2°).
    x0 = plant.initial_state(euler_rad=(math.radians(20.0), 0.0, 0.0))
    t, xs, _ = simulate(
        plant, ctl, x0, fq.AttitudeSetpoint(0.0, 0.0, 0.0, 0.0), 3.0, 0.002, attitude=True
    )
    phi = np.degrees(euler(xs)[:, 0])
    ts_inner = settling_time(t, phi, 0.0, 0.2)
    assert ts_inner == pytest.approx(rep.inner_settling_time_s, rel=0.2)


@pytest.mark.parametrize("vehicle", VEHICLES)
def test_20deg_initial_bank_recovers(vehicle):
    plant, ctl, rep = fq.controller_from_files(vehicle)
    sp = fq.QuadSetpoint((0.0, 0.0, -2.0), 0.0)
    x0 = plant.initial_state(pos_ned_m=sp.pos_ned_m, euler_rad=(math.radians(20.0), 0.0, 0.0))
    t, xs, _ = simulate(plant, ctl, x0, sp, 30.0, 0.005)
    ang = np.degrees(euler(xs))
    after = t > 2.0 * rep.inner_settling_time_s
    assert (
        np.abs(ang[after, :2]).max() < 2.0
    )  # level again (position loop asks for < 2° afterwards)
    assert np.abs(xs[:, 2] + 2.0).max() < 0.1  # altitude loss bounded: 10 cm
    assert np.linalg.norm(xs[-1, 0:3] - sp.pos_ned_m) < 0.05  # drifted back towards the setpoint


@pytest.mark.parametrize("vehicle", VEHICLES)
def test_rotor_saturation_never_gives_nan_or_runaway(vehicle):
    plant, ctl, _ = fq.controller_from_files(vehicle)
    p = plant.params
    # Violent start: 60° bank, 45° pitch, 5 rad/s tumble, and a setpoint 50 m away and 20 m up.
    x0 = plant.initial_state(euler_rad=(math.radians(60.0), math.radians(45.0), 0.0))
    x0[10:13] = (5.0, -3.0, 2.0)
    sp = fq.QuadSetpoint((30.0, 40.0, -20.0), 1.0)
    t, xs, us = simulate(plant, ctl, x0, sp, 30.0, 0.005)
    assert np.all(np.isfinite(xs)) and np.all(np.isfinite(us))
    assert np.all(us >= p.omega_min_radps - 1e-9) and np.all(us <= p.omega_max_radps + 1e-9)
    assert np.all(xs[:, 13:17] <= p.omega_max_radps + 1e-6)
    lim = ctl.limits
    ang = np.degrees(euler(xs))
    late = t > 5.0  # after the recovery transient
    v_ned = xs[:, 7:10]  # FRD ≈ NED directions once level; the norm is frame-free
    speed = np.linalg.norm(v_ned, axis=1)
    assert (
        speed.max()
        < 2.0 * math.hypot(math.sqrt(2.0) * lim.max_speed_mps, lim.max_vertical_speed_mps) + 3.0
    )
    assert speed[late].max() < 1.2 * math.hypot(
        math.sqrt(2.0) * lim.max_speed_mps, lim.max_vertical_speed_mps
    )
    assert np.abs(ang[late, :2]).max() < math.degrees(lim.max_tilt_rad) + 5.0
    assert np.max(np.abs(ang[t > 10.0, 2] - math.degrees(1.0))) < 2.0  # heading reached
    # Moving towards the far setpoint at no more than the speed limit (plus transients).
    assert np.linalg.norm(xs[-1, 0:3] - sp.pos_ned_m) < np.linalg.norm(sp.pos_ned_m)


def test_steady_wind_offset_matches_static_balance(minidrone):
    """Steady wind W along y: drag ν W² balances the tilt; the offset is y = K2 F / (m g K0)."""
    plant0, _, rep = minidrone
    p = plant0.params
    wind = 2.0
    plant = type(plant0)(p, wind_ned_mps=(0.0, wind, 0.0))
    ctl = fq.QuadrotorController(p, rep.gains)
    t, xs, _ = simulate(
        plant, ctl, plant.initial_state(), fq.QuadSetpoint((0.0, 0.0, 0.0)), 60.0, 0.01
    )
    force = p.drag_nu_kgpm * wind**2  # seed: D = ν V_a²
    k0, _, k2, _ = rep.gains.k_lat
    # Equilibrium: g φ + F/m = 0 (v̇ = 0) and k0 y + k2 φ = 0 (L_c = 0, p = v = 0).
    y_ss = k2 * force / (p.mass_kg * p.g_mps2 * k0)
    assert xs[-1, 1] == pytest.approx(
        y_ss, rel=0.03
    )  # tilt changes thrust direction by cos φ ≈ 0.999


def test_wind_gust_rejection_is_bounded(minidrone):
    """A 1-cosine gust (peak 3 m/s, 2 s): deviation below the steady-wind offset of the peak, then
    back."""
    plant0, _, rep = minidrone
    p = plant0.params
    peak, length = 3.0, 2.0

    def gust(t):
        s = t - 1.0  # gust from t = 1 s to 1 s + length
        v = (
            0.5 * peak * (1.0 - math.cos(2.0 * math.pi * s / length))
            if 0.0 <= s <= length
            else 0.0
        )
        return (0.0, v, 0.0)

    plant = type(plant0)(p, wind_ned_mps=gust)
    ctl = fq.QuadrotorController(p, rep.gains)
    t, xs, _ = simulate(
        plant, ctl, plant.initial_state(), fq.QuadSetpoint((0.0, 0.0, 0.0)), 40.0, 0.005
    )
    k0, _, k2, _ = rep.gains.k_lat
    bound = k2 * p.drag_nu_kgpm * peak**2 / (p.mass_kg * p.g_mps2 * k0)
    dev = np.abs(xs[:, 1])
    assert 0.0 < dev.max() < bound
    assert dev[-1] < 0.02 * bound + 1e-3  # recovered
    assert np.abs(xs[:, 2]).max() < 0.01


def test_lqr_nonlinear_step_settles_as_its_linear_model_predicts():
    plant, ctl, rep = fq.controller_from_files("minidrone", method="lqr")
    t, xs, _ = simulate(
        plant, ctl, plant.initial_state(), fq.QuadSetpoint((0.0, 1.0, 0.0)), 15.0, 0.005
    )
    models = ql.hover_models(plant)
    sys = control.ss(
        fq.closed_loop(models.lateral, rep.gains.k_lat), np.zeros((4, 1)), np.eye(4), 0
    )
    tl = np.linspace(0.0, 15.0, 3001)
    yl = 1.0 + control.initial_response(sys, tl, [-1.0, 0, 0, 0]).outputs[0]
    assert settling_time(t, xs[:, 1], 1.0, 0.01) == pytest.approx(
        settling_time(tl, yl, 1.0, 0.01), rel=0.1
    )
    np.testing.assert_allclose(np.interp(tl, t, xs[:, 1]), yl, atol=0.02)


# --------------------------------------------------------------------------------------- bad input
def test_bad_gains_file_is_refused_naming_file_and_key(tmp_path):
    from pathlib import Path

    good = (
        Path(__file__).resolve().parents[2] / "config" / "gains" / "quad_minidrone.yaml"
    ).read_text()
    cases = (
        ("method: pole_placement ", "method: pid ", "method"),
        ("attitude: {zeta: 0.7,", "attitude: {zeta: -0.7,", "pole_placement.attitude.zeta"),
        ("max_tilt_deg: 30.0", "max_tilt_deg: 95.0", "limits.max_tilt_deg"),
        (
            "vertical: {max_state: [0.2, 0.5]",
            "vertical: {max_state: [0.2]",
            "lqr.vertical.max_state",
        ),
    )
    for old, new, key in cases:
        assert old in good, old
        path = tmp_path / "quad_bad.yaml"
        path.write_text(good.replace(old, new, 1))
        with pytest.raises(ConfigError) as err:
            fq.load_gains(str(path))
        assert str(path) in str(err.value) and key in str(err.value), str(err.value)
    # Gains of one vehicle refused for another.
    with pytest.raises(
        ConfigError, match="quad_minidrone.yaml: vehicle: gains are for 'minidrone'"
    ):
        fq.controller_from_files("x500", gains_file="quad_minidrone")


def test_setpoint_and_spec_validation():
    with pytest.raises(ValueError):
        fq.QuadSetpoint((0.0, float("nan"), 0.0))
    with pytest.raises(ValueError):
        fq.LoopSpec(0.7, -1.0)
    with pytest.raises(ValueError):
        fq.QuadGains("lqr", (1, 1, -1, 1), (1, 1, 1, 1), (1, 1), (1, 1))
    sp = fq.QuadSetpoint((1.0, 2.0, 3.0), 0.5)
    assert fq.QuadSetpoint.from_array(sp.to_array()) == sp


# ----------------------------------------------------------------------------------------- kernels
def test_compiled_kernels_equal_their_python_source(minidrone):
    """numba kernels (no fastmath) reproduce the interpreted source to round-off."""
    from flight_sim import quadrotor_kernels as fsq

    plant, ctl, _ = minidrone
    rng = np.random.default_rng(7)
    x = plant.initial_state(euler_rad=(0.4, -0.3, 2.0))
    x[7:13] = rng.normal(0.0, 1.0, 6)
    u = plant.params.hover_omega_radps * rng.uniform(0.5, 1.6, 4)
    prm = plant.kernel_params()
    prm[fsq.P_WIND : fsq.P_WIND + 3] = (1.0, -2.0, 0.5)
    a, b = np.empty(17), np.empty(17)
    np.testing.assert_allclose(
        fsq.quad_rhs(0.0, x, u, prm, a), fsq.quad_rhs_py(0.0, x, u, prm, b), rtol=1e-12, atol=1e-12
    )
    xa, xb = x.copy(), x.copy()
    fsq.quad_rk4_step(0.0, xa, u, prm, 0.01, np.zeros((5, 17)))
    fsq.quad_rk4_step_py(0.0, xb, u, prm, 0.01, np.zeros((5, 17)))
    np.testing.assert_allclose(xa, xb, rtol=1e-12, atol=1e-12)
    sp = fq.QuadSetpoint((3.0, -4.0, -2.0), 1.0).to_array()
    cp = ctl.kernel_params()
    oa, ob = np.empty(12), np.empty(12)
    for mode in (fq.MODE_POSITION, fq.MODE_ATTITUDE):
        np.testing.assert_allclose(
            fq.control_law(x, sp, mode, cp, oa), fq.control_law_py(x, sp, mode, cp, ob), rtol=1e-12
        )
    wrench = (-2.0, 0.01, -0.02, 0.003)
    minv = plant.params.mixer_inv.ravel().copy()
    lo, hi = plant.params.thrust_min_n, plant.params.thrust_max_n
    np.testing.assert_allclose(
        fq.allocate_kernel(minv, lo, hi, *wrench, np.empty(4)),
        fq.allocate_py(minv, lo, hi, *wrench, np.empty(4)),
        rtol=1e-12,
    )


def test_fused_run_equals_step_by_step(minidrone):
    plant, ctl, _ = minidrone
    sp = fq.QuadSetpoint((0.5, 1.0, -0.5), 0.3)
    xa = plant.initial_state(euler_rad=(0.2, 0.0, 0.0))
    xb = xa.copy()
    ctl.run(plant, 0.0, xa, sp, 0.005, 400)
    rk = RK4(plant.rhs, 17, plant.post_step)
    for k in range(400):
        rk.step(k * 0.005, xb, ctl.step(k * 0.005, xb, sp), 0.005)
    np.testing.assert_allclose(xa, xb, rtol=1e-10, atol=1e-12)
    with pytest.raises(ValueError, match="float64 array of 17"):
        ctl.run(plant, 0.0, [0.0] * 17, sp, 0.005, 1)
