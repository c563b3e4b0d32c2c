"""Transfer functions, seed forms, static gains and step information against seed 000.

Seed 000, short-period sub-block of the printed matrix (Ai = Ar[2:4, 2:4]):
α/δm = (−0.1798 s − 13.88)/(s² + 1.569 s + 13.84), static gain −1.002661;
q/δm = (−13.74 s − 8.451)/(s² + 1.569 s + 13.84), static gain −0.610736;
T_α = 1.625 s, K3 = −0.611 s⁻¹, ω_af = 3.720 rad/s, ξ_af = 0.211;
Γz/δm: K1 = −165.275 m/s²/rad, ω_z = 6.856 rad/s, τ_z = 0.017 s (see the sign note below);
5 % settling (MATLAB stepinfo on a 1 ms grid): 3.63 s (α), 5.83 s (q).  python-control 0.10.2 on
the same block and grid gives 3.647 s and 5.836 s (issue 3): tested within 2 % of the seed.
Phugoid sub-block: V/δm static gain −2.510536, γ/δm 1.014866.
"""

import numpy as np
import pytest

from flight_control.analysis import transfer as T
from flight_control.analysis.linear_model import load_model


@pytest.fixture(scope="module")
def printed():
    return load_model("seed000_printed")


@pytest.fixture(scope="module")
def short_period(printed):
    sp = printed.submodel(["alpha_rad", "q_radps"])
    v_eq, z_alpha, z_dm = printed.airspeed_mps, printed.A[1, 2], printed.B[1, 0]
    # Gamma_z = -V_eq (Z_alpha alpha + Z_dm dm) (seed 000), outputs alpha, q, Gamma_z
    c = np.array([[1.0, 0.0], [0.0, 1.0], [-v_eq * z_alpha, 0.0]])
    d = np.array([[0.0], [0.0], [-v_eq * z_dm]])
    return sp.with_outputs(
        c, d, ("alpha_rad", "q_radps", "gamma_z_mps2"), ("rad", "rad/s", "m/s^2")
    )


def test_alpha_and_q_transfer_functions(short_period):
    ga = T.transfer_function(short_period, "alpha_rad", "elevator")
    num, den = np.squeeze(ga.num[0][0]), np.squeeze(ga.den[0][0])
    assert np.allclose(den, [1.0, 1.569, 13.84], atol=[0, 5e-4, 5e-3])
    assert np.allclose(num, [-0.1798, -13.88], atol=[5e-5, 5e-3])
    gq = T.transfer_function(short_period, "q_radps", "elevator")
    assert np.allclose(np.squeeze(gq.num[0][0]), [-13.74, -8.451], atol=[5e-3, 5e-4])


def test_static_gains(short_period, printed):
    # the seed's -1.002661 / -0.610736 used B = -13.7381 / -13.7335 variants; with the printed
    # -13.735: 0.1 %
    assert T.static_gain(short_period, "alpha_rad", "elevator") == pytest.approx(-1.003, rel=1e-3)
    assert T.static_gain(short_period, "q_radps", "elevator") == pytest.approx(-0.611, rel=1e-3)
    ph = printed.submodel(["V_rel", "gamma_rad"])
    assert T.static_gain(ph, "V_rel", "elevator") == pytest.approx(-2.510536, rel=5e-3)
    assert T.static_gain(ph, "gamma_rad", "elevator") == pytest.approx(1.014866, rel=5e-3)


def test_seed_form_q(short_period):
    f = T.seed_form(T.transfer_function(short_period, "q_radps", "elevator"))
    assert f.time_constant_s == pytest.approx(1.625, abs=5e-4)  # T_alpha
    assert f.gain == pytest.approx(-0.611, abs=5e-4)  # K3
    assert f.wn_radps == pytest.approx(3.720, abs=5e-4)
    assert f.zeta == pytest.approx(0.211, abs=5e-4)


def test_seed_form_gamma_z(short_period):
    """|K1| = 165.275 and |τ_z| = 0.017 as printed; the signs follow the seed's own formulas
    (K1 = −V(−m_α Z_δm + m_δm Z_α)/(−m_q Z_α − m_α) > 0, τ_z = −Z_δm m_q/(−m_α Z_δm + m_δm Z_α) < 0
    with the printed numbers), opposite to the printed values: docs/seed000_findings.md."""
    f = T.seed_form(T.transfer_function(short_period, "gamma_z_mps2", "elevator"))
    assert abs(f.gain) == pytest.approx(165.275, rel=1e-3)
    assert f.omega_z_radps == pytest.approx(6.856, abs=5e-4)
    assert abs(f.tau_z_s) == pytest.approx(0.017, abs=5e-4)
    # formula signs, evaluated independently from the printed derivatives
    z_a, m_a, m_q, z_dm, m_dm, v = 0.7884, -13.2258, -0.7808, 0.1798, -13.735, 270.6795
    k1 = -v * (-m_a * z_dm + m_dm * z_a) / (-m_q * z_a - m_a)
    tau = -z_dm * m_q / (-m_a * z_dm + m_dm * z_a)
    assert f.gain == pytest.approx(k1, rel=1e-6) and f.tau_z_s == pytest.approx(tau, rel=1e-6)
    assert k1 > 0 and tau < 0


def test_settling_times_on_fine_grid(short_period):
    sa = T.step_info(
        T.state_space(short_period, "alpha_rad", "elevator"), t_final_s=20.0, dt_s=1e-3
    )
    sq = T.step_info(T.state_space(short_period, "q_radps", "elevator"), t_final_s=20.0, dt_s=1e-3)
    assert sa.settling_5pct_s == pytest.approx(3.63, rel=0.02)
    assert sq.settling_5pct_s == pytest.approx(5.83, rel=0.02)
    assert sa.settling_5pct_s == pytest.approx(
        3.647, abs=2e-3
    )  # python-control, 1 ms grid (issue 3)
    assert sq.settling_5pct_s == pytest.approx(5.836, abs=2e-3)
    # 2 % settling: the seed's envelope estimate ln(50)/(xi w) = 4.99 s bounds the exact one from
    # above
    assert sa.settling_2pct_s < 4.99 and sa.settling_2pct_s > sa.settling_5pct_s
    assert sa.steady_state == pytest.approx(-1.0025, rel=1e-3)
    assert sa.overshoot_pct > 0 and 0 < sa.rise_time_s < 1.0


def test_step_info_default_grid_is_the_slowest_pole():
    import control

    g = control.tf([1.0], [1.0, 1.0])  # first order, tau = 1 s: 5 % settling = ln 20 = 2.996 s
    info = T.step_info(g)
    assert info.t_final_s == pytest.approx(10.0)
    assert info.settling_5pct_s == pytest.approx(np.log(20.0), abs=2e-3)
    assert info.settling_2pct_s == pytest.approx(np.log(50.0), abs=2e-3)
    assert info.rise_time_s == pytest.approx(np.log(9.0), abs=2e-3)  # 10-90 %: ln 0.9/0.1


def test_poles_zeros_and_root_locus(short_period):
    sys = T.state_space(short_period, "q_radps", "elevator")
    poles, zeros = T.poles_zeros(sys)
    assert sorted(np.abs(poles)) == pytest.approx([3.7204, 3.7204], abs=1e-4)
    assert zeros[0].real == pytest.approx(-1.0 / 1.6253, rel=1e-3)  # zero at -1/T_alpha
    gains, roots = T.root_locus(sys, gains=np.array([0.0, 1.0]))
    assert roots.shape == (2, 2)
    assert sorted(np.abs(roots[0])) == pytest.approx([3.7204, 3.7204], abs=1e-4)


def test_unknown_names_are_refused(short_period):
    with pytest.raises(KeyError, match="no input 'rudder'"):
        T.transfer_function(short_period, "q_radps", "rudder")
    with pytest.raises(KeyError, match="no state 'beta'"):
        T.transfer_function(short_period, "beta", "elevator")
