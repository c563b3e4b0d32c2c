"""Continuous turbulence (flight_sim.environment.turbulence) shown correct by statistics.

References
----------
[8785C]  MIL-F-8785C, "Flying qualities of piloted airplanes" (1980), 3.7.2: the Dryden and von
         Karman spectra (Table IV), low-altitude lengths and intensities (Figs. 10, 11), the
         exceedance curves (Fig. 7 = MIL-HDBK-1797 Fig. 266).
[1797]   MIL-HDBK-1797 (1997) Appendix A 4.9.2: the rational von Karman filters (coefficients
         0.25 / 1.357 / 0.1987 and 2.7478 / 0.3398 / 2.9958 / 1.9754 / 0.1539), written out here
         from the handbook, independently of the state-space code under test.
[Welch]  P. D. Welch, IEEE Trans. Audio Electroacoust. 15(2), 1967: the averaged-periodogram
         estimator, its chi-square distribution and the variance reduction of overlapped segments.

How the tolerances are set (no test passes by luck): every statistical check is a two-sided
(1 - ALPHA) interval of the estimator's own sampling distribution, with ALPHA = 1e-6 per check
(about 200 checks: family-wise error < 2e-4 for any seed):

* variance: the estimator mean(y^2) (the process mean is 0 and the start stationary, so it is
  unbiased) has variance 2/N sum_m R(m dt)^2 = (2 pi / (N dt)) int_0^{omega_N} Phi_a(omega)^2
  d omega for a Gaussian process (Phi_a the aliased analytic spectrum, Parseval), computed from
  the analytic spectrum, not from the filters; the check is |mean(y^2) / sigma^2 - 1| <= z SE.
* PSD: scipy.signal.welch (Hann, 50 % overlap) averaged over the bins of each band (5 per decade,
  0.01-10 rad/s, the 747's band at 250 m/s); the band mean is chi-square with nu equivalent
  degrees of freedom, nu = 2 / (relative variance), the relative variance from the window's
  measured correlations between overlapping segments and between adjacent bins [Welch]; the
  ratio estimate / expected must lie within chi2(nu) quantiles / nu.  The expected value is the
  analytic spectrum folded at the sampling rate (aliasing, computed from the formula).  Window
  leakage is below 0.3 % at the lowest band (>= 10 bins from zero, Hann kernel second moment
  < 1 bin^2 on a spectrum no steeper than omega^2), well inside the narrowest interval (+-4 %).
"""

import math

import numpy as np
import pytest
import scipy.integrate
import scipy.signal
import scipy.stats

from flight_sim.constants import FT_M
from flight_sim.environment import turbulence as turb
from flight_sim.environment.turbulence_scales import (
    KNOT_MPS,
    TurbulenceScales,
    high_altitude_sigma_mps,
    mil_f_8785c_scales,
)
from flight_sim.jit import python_twin

ALPHA = 1e-6
Z = scipy.stats.norm.isf(ALPHA / 2)
# The 747 (Etkin's data, shared/reference/b747_etkin.yaml): b = 195.68 ft; cruise at 250 m/s.
WINGSPAN_M = 195.68 * FT_M
AIRSPEED_MPS = 250.0
ALTITUDE_M = 20_000 * FT_M
DT_S = 0.05
NPERSEG = 2**17  # 6554 s: bin spacing 9.6e-4 rad/s, the 0.01 rad/s band starts at bin 10
N_SAMPLES = NPERSEG * 12  # 23 half-overlapped segments
BAND_EDGES = np.logspace(-2, 1, 16)  # rad/s
COMPONENTS = turb.COMPONENTS


def _aliased(fn, omega, dt, k_max=100):
    """sum_k Phi(|omega + k omega_s|), one-sided Phi folded at the Nyquist rate."""
    ws = 2 * math.pi / dt
    k = np.arange(-k_max, k_max + 1)[:, None]
    return np.sum(fn(np.abs(omega[None, :] + k * ws)), axis=0)


def _gain2(f, noise, out, omega):
    """|C_out (j omega I - A)^-1 B_noise|^2 of the filters' continuous model."""
    eye = np.eye(f.n_states)
    return np.array(
        [abs(f.c[out] @ np.linalg.solve(1j * w * eye - f.a, f.b[:, noise])) ** 2 for w in omega]
    )


def _rational_vk_psd(component, omega, scales, v, b):
    """|H|^2 of the MIL-HDBK-1797 rational von Karman filters [1797] (rates: the Dryden rate
    filters on them), written out from the handbook."""
    s = 1j * omega

    def lat(sigma, length):
        t = length / v
        num = 1 + 2.7478 * t * s + 0.3398 * (t * s) ** 2
        den = 1 + 2.9958 * t * s + 1.9754 * (t * s) ** 2 + 0.1539 * (t * s) ** 3
        return sigma**2 * length / (math.pi * v) * np.abs(num / den) ** 2

    if component == "u":
        t = scales.length_u_m / v
        h = (1 + 0.25 * t * s) / (1 + 1.357 * t * s + 0.1987 * (t * s) ** 2)
        return scales.sigma_u_mps**2 * 2 * scales.length_u_m / (math.pi * v) * np.abs(h) ** 2
    if component == "v":
        return lat(scales.sigma_v_mps, scales.length_v_m)
    if component == "w":
        return lat(scales.sigma_w_mps, scales.length_w_m)
    if component == "q":
        g = np.abs((s / v) / (1 + 4 * b / (math.pi * v) * s)) ** 2
        return g * lat(scales.sigma_w_mps, scales.length_w_m)
    if component == "r":
        g = np.abs((s / v) / (1 + 3 * b / (math.pi * v) * s)) ** 2
        return g * lat(scales.sigma_v_mps, scales.length_v_m)
    return turb.analytic_psd(component, omega, scales, v, b, "dryden")


def _target(model, component, scales):
    """The spectrum the filters are meant to produce: Dryden's exactly; for von Karman the
    published rational filters (their distance to the exact spectrum is checked separately)."""
    if model == "dryden":
        return lambda w: turb.analytic_psd(component, w, scales, AIRSPEED_MPS, WINGSPAN_M)
    return lambda w: _rational_vk_psd(component, w, scales, AIRSPEED_MPS, WINGSPAN_M)


@pytest.fixture(scope="module")
def records():
    """One long moderate-turbulence record per model at the 747's cruise condition."""
    out = {}
    for model in turb.MODELS:
        field = turb.TurbulenceField(model, WINGSPAN_M, DT_S, seed=20261218, severity="moderate")
        y = field.run(N_SAMPLES, ALTITUDE_M, AIRSPEED_MPS)
        out[model] = (model, field.scales_at(ALTITUDE_M), y)
    return out


@pytest.fixture(params=turb.MODELS)
def record(request, records):
    return records[request.param]


# ------------------------------------------------------------------------------- scales
def test_scales_follow_mil_f_8785c():
    # Medium/high altitude, Fig. 7 read at its own altitudes (moderate = 1e-3): 10.1 ft/s at
    # 7500 ft, 5.0 ft/s at 35000 ft; L = 1750 ft (Dryden) / 2500 ft (von Karman).
    s = mil_f_8785c_scales(7500 * FT_M, "moderate", "dryden")
    assert s.sigma_w_mps == pytest.approx(10.1 * FT_M, rel=1e-12)
    assert s.sigma_u_mps == s.sigma_v_mps == s.sigma_w_mps
    assert s.length_u_m == pytest.approx(1750 * FT_M, rel=1e-12)
    s = mil_f_8785c_scales(35000 * FT_M, "severe", "von_karman")
    assert s.sigma_w_mps == pytest.approx(16.0 * FT_M, rel=1e-12)
    assert s.length_w_m == pytest.approx(2500 * FT_M, rel=1e-12)
    assert high_altitude_sigma_mps(45000 * FT_M, 1e-2) == 0.0
    # Low altitude: sigma_w = 0.1 W20 (light 15 kt); at 1000 ft k = 0.177 + 0.823 = 1, so
    # L_u = L_w = 1000 ft and sigma_u = sigma_w; at 100 ft, hand values of the formulas.
    s = mil_f_8785c_scales(1000 * FT_M, "light")
    assert s.sigma_w_mps == pytest.approx(1.5 * KNOT_MPS, rel=1e-12)
    assert s.sigma_u_mps == pytest.approx(1.5 * KNOT_MPS, rel=1e-12)
    assert s.length_u_m == pytest.approx(1000 * FT_M, rel=1e-12)
    s = mil_f_8785c_scales(100 * FT_M, "severe")
    k = 0.177 + 0.0823  # 0.2593
    assert s.length_w_m == pytest.approx(100 * FT_M, rel=1e-12)
    assert s.length_u_m == pytest.approx(100 / k**1.2 * FT_M, rel=1e-12)  # 505.17 ft
    assert s.length_u_m / FT_M == pytest.approx(505.17, abs=0.01)  # e^(1.2 * 1.3498)
    assert s.sigma_u_mps == pytest.approx(4.5 * KNOT_MPS / k**0.4, rel=1e-12)
    # 1000-2000 ft: linear between the two (1500 ft: the mean of 1000 ft and 2000 ft).
    lo, mid, hi = (mil_f_8785c_scales(h * FT_M, "moderate") for h in (1000, 1500, 2000))
    assert mid.sigma_w_mps == pytest.approx(0.5 * (lo.sigma_w_mps + hi.sigma_w_mps), rel=1e-12)
    assert mid.length_u_m == pytest.approx(0.5 * (lo.length_u_m + hi.length_u_m), rel=1e-12)


@pytest.mark.parametrize(
    "kwargs, text",
    [
        ({"severity": "extreme"}, "severity 'extreme'"),
        ({"model": "karman"}, "model 'karman'"),
        ({"exceedance": 0.5}, "probability of exceedance 0.5"),
        ({"w20_mps": -1.0}, "w20_mps must be finite"),
    ],
)
def test_bad_turbulence_settings_are_named(kwargs, text):
    with pytest.raises(ValueError, match=text):
        mil_f_8785c_scales(100.0, **kwargs)


# ------------------------------------------------------------------------------- filters
def test_dryden_filters_are_the_spectra_and_exact_discretization():
    scales = mil_f_8785c_scales(ALTITUDE_M, "moderate")
    f = turb.build_filters(scales, AIRSPEED_MPS, WINGSPAN_M, DT_S, "dryden")
    omega = np.logspace(-3, 2, 200)
    for j, comp in enumerate(COMPONENTS):
        noise = {"u": 0, "v": 1, "w": 2, "p": 3, "q": 2, "r": 1}[comp]
        want = turb.analytic_psd(comp, omega, scales, AIRSPEED_MPS, WINGSPAN_M)
        np.testing.assert_allclose(_gain2(f, noise, j, omega), want, rtol=1e-9, err_msg=comp)
    # Dryden velocity variances are sigma^2 exactly (the spectra integrate to it).
    var = turb.filter_variance(f)
    np.testing.assert_allclose(var[:3], [scales.sigma_u_mps**2] * 3, rtol=1e-9)
    # Exact discretization: Phi = expm(A dt) (scipy's zero-order-hold discretization), and the
    # continuous stationary covariance is the discrete one (P = Phi P Phi^T + Q_d): only the
    # exact Q_d keeps it.
    phi_zoh = scipy.signal.cont2discrete((f.a, f.b, f.c, np.zeros((6, 4))), DT_S)[0]
    np.testing.assert_allclose(f.phi, phi_zoh, atol=1e-13)
    qd = f.gain @ f.gain.T
    p = f.p_stationary
    np.testing.assert_allclose(f.phi @ p @ f.phi.T + qd, p, atol=1e-12 * np.abs(p).max())


def test_von_karman_rational_filters_against_the_exact_spectrum():
    """[1797]'s rational filters against the exact von Karman spectra: within 0.15 dB (u) and
    0.20 dB (v, w) for L omega / V <= 10, 0.93 dB (u) and 0.49 dB (v, w) to L omega / V = 30.5
    (10 rad/s for the 747 at 250 m/s, L = 2500 ft), always below the exact spectrum there; their
    variance 0.9687 / 0.9623 of sigma^2 (the omega^-2 tail)."""
    scales = TurbulenceScales(1.0, 1.0, 1.0, 1.0, 1.0, 1.0)
    v, b = 1.0, 0.1
    f = turb.build_filters(scales, v, b, 0.01, "von_karman")
    for comp, j, db10, db30, var in (("u", 0, 0.15, 0.94, 0.9687), ("w", 2, 0.21, 0.50, 0.9623)):
        lo = np.logspace(-3, 1, 400)
        hi = np.logspace(1, math.log10(30.5), 100)
        for omega, bound in ((lo, db10), (hi, db30)):
            exact = turb.analytic_psd(comp, omega, scales, v, b, "von_karman")
            err_db = 10 * np.log10(_gain2(f, j, j, omega) / exact)
            assert np.max(np.abs(err_db)) <= bound, (comp, np.max(np.abs(err_db)))
        # Variance of the filter against the exact spectrum's sigma^2 = 1.
        assert turb.filter_variance(f)[j] == pytest.approx(var, abs=1e-4)
        # The exact spectrum integrates to sigma^2 (the omega^-5/3 tail integrated apart).
        exact_var = sum(
            scipy.integrate.quad(
                lambda w, c=comp: turb.analytic_psd(c, w, scales, v, b, "von_karman"),
                lo,
                hi,
                limit=400,
            )[0]
            for lo, hi in ((0, 10), (10, 1e4), (1e4, np.inf))
        )
        # 1 - 1.1e-5: MIL-F-8785C rounds the constant a = 1.33934... (Gamma functions) to 1.339.
        assert exact_var == pytest.approx(1.0, rel=2e-5)


# ------------------------------------------------------------------------------- determinism
def test_a_seed_gives_a_bit_identical_run_whatever_the_path():
    args = ("von_karman", WINGSPAN_M, 0.01)
    a = turb.TurbulenceField(*args, seed=5, severity="severe")
    b = turb.TurbulenceField(*args, seed=5, severity="severe", block_steps=3)
    c = turb.TurbulenceField(*args, seed=6, severity="severe")
    ya = a.run(3000, 300.0, 80.0)
    yb = np.array([b.sample(k * 0.01 + 0.004, 300.0, 80.0) for k in range(3000)])
    np.testing.assert_array_equal(ya, yb)
    assert not np.array_equal(ya, c.run(3000, 300.0, 80.0))
    a.reset()
    np.testing.assert_array_equal(a.run(3000, 300.0, 80.0), ya)
    # The RK4 stages of one step (t, t + dt/2, t + dt - 1 ns) see one sample; the step's end
    # (t + dt from integer ns) is the next one.
    d = turb.TurbulenceField(*args, seed=5, severity="severe")
    y0 = d.sample(0.0, 300.0, 80.0)
    np.testing.assert_array_equal(d.sample(0.005, 300.0, 80.0), y0)
    np.testing.assert_array_equal(d.sample(0.009999999, 300.0, 80.0), y0)
    np.testing.assert_array_equal(d.sample(3 * 0.01 / 3, 300.0, 80.0), ya[1])
    with pytest.raises(ValueError, match="before the last sample"):
        d.sample(0.0, 300.0, 80.0)


def test_compiled_step_equals_its_python_twin():
    f = turb.build_filters(mil_f_8785c_scales(100.0, "severe"), 70.0, 30.0, 0.01, "von_karman")
    rng = np.random.default_rng(3)
    z = rng.standard_normal((500, f.n_states))
    out = []
    for step in (turb.turbulence_step, python_twin(turb.turbulence_step)):
        x = np.linspace(-1, 1, f.n_states)
        y = np.empty((500, 6))
        for k in range(500):
            step(x, f.phi, f.gain, z[k], f.c, y[k], np.empty(f.n_states))
        out.append(y)
    np.testing.assert_allclose(out[0], out[1], rtol=0, atol=1e-14 * np.abs(out[1]).max())


def test_filters_are_made_again_when_the_airspeed_moves():
    field = turb.TurbulenceField("dryden", 30.0, 0.01, seed=1, severity="light")
    field.sample(0.0, 500.0, 60.0)
    field.sample(0.01, 500.0, 61.0)  # 1.7 %: kept
    assert field.retunes == 0
    field.sample(0.02, 500.0, 70.0)
    assert field.retunes == 1 and field.filters.airspeed_mps == 70.0


# ------------------------------------------------------------------------------- statistics
def _variance_se(fn):
    """Standard error of mean(y^2) over N_SAMPLES for the spectrum fn (module docstring)."""
    wn = math.pi / DT_S
    omega = np.linspace(0.0, wn, 4001)
    phi_a = _aliased(fn, omega, DT_S)
    integral = scipy.integrate.trapezoid(phi_a**2, omega)
    return math.sqrt(2 * math.pi / (N_SAMPLES * DT_S) * integral)


@pytest.mark.parametrize("j", range(6), ids=COMPONENTS)
def test_variance_against_sigma_squared(record, j):
    model, scales, y = record
    comp = COMPONENTS[j]
    fn = _target(model, comp, scales)
    target_var = (
        scipy.integrate.quad(fn, 0, 10, limit=800, points=(0.01, 0.1, 1))[0]
        + scipy.integrate.quad(fn, 10, np.inf, limit=800)[0]
    )
    if comp in "uvw":
        sigma2 = {"u": scales.sigma_u_mps, "v": scales.sigma_v_mps, "w": scales.sigma_w_mps}[
            comp
        ] ** 2
        # Dryden: sigma^2 exactly; von Karman: the rational filters' 0.9687 / 0.9623 of it.
        ratio = 1.0 if model == "dryden" else (0.9687 if comp == "u" else 0.9623)
        assert target_var == pytest.approx(ratio * sigma2, rel=2e-4)
    est = float(np.mean(y[:, j] ** 2))
    se = _variance_se(fn)
    assert abs(est - target_var) <= Z * se, (model, comp, est / target_var - 1, se / target_var)


def _window_correlations(n):
    """Correlation of Hann periodograms between half-overlapped segments and between adjacent
    bins (lags 1, 2) of one segment, from the window itself [Welch]."""
    w = scipy.signal.get_window("hann", n)
    seg = (np.sum(w[: n // 2] * w[n // 2 :]) / np.sum(w**2)) ** 2
    w2 = w**2
    k = np.arange(n)
    bins = [abs(np.sum(w2 * np.exp(-2j * np.pi * lag * k / n))) ** 2 / np.sum(w2) ** 2
            for lag in (1, 2)]  # fmt: skip
    return seg, bins


def _band_check(model, comp, y_j, want_fn, widen_db=0.0):
    """Every band's mean Welch estimate over the mean of ``want_fn`` (aliased) within the
    chi-square interval of the band (module docstring), widened by ``widen_db`` each side."""
    f_hz, pxx = scipy.signal.welch(
        y_j, fs=1.0 / DT_S, window="hann", nperseg=NPERSEG, detrend=False
    )
    omega = 2 * math.pi * f_hz
    band = (omega >= BAND_EDGES[0]) & (omega < BAND_EDGES[-1])
    omega, est = omega[band], pxx[band] / (2 * math.pi)  # per Hz -> per rad/s, one-sided
    n_seg = (len(y_j) - NPERSEG) // (NPERSEG // 2) + 1
    seg_c, bin_c = _window_correlations(NPERSEG)
    seg_factor = 1 + 2 * (1 - 1 / n_seg) * seg_c
    want = _aliased(want_fn, omega, DT_S)
    widen = 10 ** (widen_db / 10)
    for lo, hi in zip(BAND_EDGES[:-1], BAND_EDGES[1:], strict=True):
        sel = (omega >= lo) & (omega < hi)
        m = int(sel.sum())
        assert m >= 6
        bin_factor = 1 + sum(2 * (1 - (lag + 1) / m) * c for lag, c in enumerate(bin_c))
        nu = 2 * n_seg * m / (seg_factor * bin_factor)
        ratio = est[sel].mean() / want[sel].mean()
        lo_q = scipy.stats.chi2.ppf(ALPHA / 2, nu) / nu / widen
        hi_q = scipy.stats.chi2.isf(ALPHA / 2, nu) / nu * widen
        assert lo_q <= ratio <= hi_q, (model, comp, lo, ratio, lo_q, hi_q)


@pytest.mark.parametrize("j", range(6), ids=COMPONENTS)
def test_psd_against_the_analytic_spectrum(record, j):
    model, scales, y = record
    _band_check(model, COMPONENTS[j], y[:, j], _target(model, COMPONENTS[j], scales))


def test_the_von_karman_psd_is_the_exact_spectrum_within_the_filter_error(records):
    """The measured von Karman PSD against the exact spectrum [8785C], not the filters: every
    band within its chi-square interval widened by the filters' largest error in the band
    (0.93 dB, test above)."""
    model, scales, y = records["von_karman"]
    for j, comp in enumerate("uvw"):

        def exact(w, c=comp):
            return turb.analytic_psd(c, w, scales, AIRSPEED_MPS, WINGSPAN_M, model)

        _band_check(model, comp, y[:, j], exact, widen_db=0.94)


@pytest.mark.parametrize(
    "make, text",
    [
        (lambda: turb.TurbulenceField("karman", 30.0, 0.01, 1), "model 'karman'"),
        (lambda: turb.TurbulenceField("dryden", 0.0, 0.01, 1), "wingspan must be finite"),
        (lambda: turb.TurbulenceField("dryden", 30.0, -0.01, 1), "dt must be finite and > 0"),
        (lambda: turb.TurbulenceField("dryden", 30.0, 0.01, 1, "extreme"), "severity 'extreme'"),
        (
            lambda: turb.TurbulenceField("dryden", 30.0, 0.01, 1).sample(math.nan, 100.0, 50.0),
            "time must be finite",
        ),
    ],
)
def test_bad_field_input_is_named(make, text):
    with pytest.raises(ValueError, match=text):
        make()
