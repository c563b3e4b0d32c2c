"""Quadrotor cascaded attitude / position autopilot (seed 001, "Control law", "Choosing gains").

Pure controllers (no ROS).  The design works on the decoupled hover models of
:mod:`flight_sim.quadrotor_linear`; every loop is a state feedback ``Δu = −K Δx``:

* lateral (y, v, φ, p) → L_c:  ``K_lat = [k3 k4, k3, k2, k1]`` (seed: ΔL_c = −k1 Δp − k2 Δφ + k3(−k4 Δy − Δv));
* longitudinal (x, u, θ, q) → M_c:  ``K_lon = [−k3 k4, −k3, k2, k1]`` (the sign of the position/velocity
  gains flips because Δu̇ = −g Δθ while Δv̇ = +g Δφ);
* vertical (z, w) → Z_c:  ``K_z = [m ω_z², 2 ζ_z ω_z m]``;
* spin (ψ, r) → N_c:  ``K_ψ = [I_z ω_ψ², 2 ζ_ψ ω_ψ I_z]``.

Pole placement (the seed's method 2): ``k1 = 2ζω_n I``, ``k2 = ω_n² I`` place the attitude poles
(φ, p) exactly at ``−ζω_n ± iω_n√(1−ζ²)``; ``k4 = 1/T`` makes the position loop ``Δẏ = −k4 Δy`` once
the inner loops have settled (the seed's T_y = 5 s ⇒ k4 = 0.2); k3 sets the velocity loop between them:
with φ ≈ φ_c the velocity obeys ``Δv̇ = −(g k3/k2)(Δv − v_c)``, so ``k3 = k2 / (g T_v)`` gives it the
time constant T_v.  The seed leaves k3 to tuning; T_v is the gains file's ``velocity_time_constant_s``.
The separation is approximate: :func:`design` reports the exact eigenvalues of A − BK of the full
4-state loops next to the designed ones.

LQR (the seed's method 4) uses python-control ``lqr`` on the same four models with Bryson weights
``Q = diag(1/x_max²)``, ``R = 1/u_max²`` from the gains file.

The nonlinear law (:class:`QuadrotorController`) applies the same K in the heading frame (position
and velocity errors rotated by ψ), with the tilt, horizontal and vertical speed limits (each loop's
position gain turns into a limited velocity command, identical to K below the limits), a 1/(cos φ cos θ) thrust correction
and a prioritised allocation through the mixer inverse (roll/pitch first, then collective thrust, then
yaw) so attitude control survives rotor saturation.
"""
import math
from dataclasses import dataclass

import numpy as np

from flight_sim.config import ConfigError, ConfigReader, resolve
from flight_sim.quadrotor import N_ROTORS
from flight_sim.quadrotor_linear import hover_models

METHODS = ("pole_placement", "lqr")


def _check_positive(name, value):
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0.0):
        raise ValueError(f"{name} must be a finite positive number, got {value!r}")


@dataclass(frozen=True)
class LoopSpec:
    """Second-order loop specification: damping ratio ζ [-] in (0, 2] and natural frequency ω_n [rad/s]."""

    zeta: float
    omega_n_radps: float

    def __post_init__(self):
        _check_positive("zeta", self.zeta)
        if self.zeta > 2.0:
            raise ValueError(f"zeta must be in (0, 2], got {self.zeta!r}")
        _check_positive("omega_n_radps", self.omega_n_radps)

    def poles(self):
        """The two closed-loop poles [1/s] of λ² + 2ζω_n λ + ω_n² = 0."""
        return np.roots([1.0, 2.0 * self.zeta * self.omega_n_radps, self.omega_n_radps ** 2])

    @property
    def settling_time_s(self):
        """Seed's 1 % settling estimate 4.6 / (ζ ω_n) [s]."""
        return 4.6 / (self.zeta * self.omega_n_radps)


@dataclass(frozen=True)
class PolePlacementSpec:
    """Pole-placement specification of all loops.

    Attributes
    ----------
    attitude : LoopSpec
        Roll and pitch inner loops (φ, p) and (θ, q).
    velocity_time_constant_s : float
        T_v [s] of the horizontal velocity loops (sets k3).
    position_time_constant_s : float
        T [s] of the horizontal position loops, k4 = 1/T (seed: 5 s).
    altitude, yaw : LoopSpec
    """

    attitude: LoopSpec
    velocity_time_constant_s: float
    position_time_constant_s: float
    altitude: LoopSpec
    yaw: LoopSpec

    def __post_init__(self):
        _check_positive("velocity_time_constant_s", self.velocity_time_constant_s)
        _check_positive("position_time_constant_s", self.position_time_constant_s)


@dataclass(frozen=True)
class BrysonWeights:
    """LQR weights by Bryson's rule for one subsystem: largest acceptable state deviations and input."""

    max_state: tuple
    max_input: float

    def __post_init__(self):
        for i, v in enumerate(self.max_state):
            _check_positive(f"max_state[{i}]", v)
        _check_positive("max_input", self.max_input)
        object.__setattr__(self, "max_state", tuple(float(v) for v in self.max_state))

    @property
    def Q(self):
        return np.diag([1.0 / v ** 2 for v in self.max_state])

    @property
    def R(self):
        return np.array([[1.0 / self.max_input ** 2]])


@dataclass(frozen=True)
class LqrSpec:
    """Bryson weights of the four hover subsystems (state orders as in :mod:`flight_sim.quadrotor_linear`)."""

    longitudinal: BrysonWeights
    lateral: BrysonWeights
    vertical: BrysonWeights
    spin: BrysonWeights

    def __post_init__(self):
        for name, n in (("longitudinal", 4), ("lateral", 4), ("vertical", 2), ("spin", 2)):
            if len(getattr(self, name).max_state) != n:
                raise ValueError(f"{name}.max_state must have {n} entries")


@dataclass(frozen=True)
class ControlLimits:
    """Nonlinear-law limits: tilt command [rad] in (0, 80°], horizontal speed command [m/s] per
    heading-frame axis > 0, vertical speed command [m/s] > 0."""

    max_tilt_rad: float = math.radians(30.0)
    max_speed_mps: float = 2.0
    max_vertical_speed_mps: float = 1.5

    def __post_init__(self):
        _check_positive("max_tilt_rad", self.max_tilt_rad)
        if self.max_tilt_rad > math.radians(80.0):
            raise ValueError(f"max_tilt_rad must be at most 80 deg, got {math.degrees(self.max_tilt_rad):.1f} deg")
        _check_positive("max_speed_mps", self.max_speed_mps)
        _check_positive("max_vertical_speed_mps", self.max_vertical_speed_mps)


@dataclass(frozen=True)
class QuadGains:
    """State-feedback gains of the four loops (``Δu = −K Δx`` on the hover models).

    k_lon : (4,) on (x [m], u [m/s], θ [rad], q [rad/s]) → M_c [N m]
    k_lat : (4,) on (y, v, φ, p) → L_c [N m]
    k_vert : (2,) on (z [m], w [m/s]) → Z_c [N]
    k_spin : (2,) on (ψ [rad], r [rad/s]) → N_c [N m]
    """

    method: str
    k_lon: tuple
    k_lat: tuple
    k_vert: tuple
    k_spin: tuple

    def __post_init__(self):
        if self.method not in METHODS:
            raise ValueError(f"method must be one of {METHODS}, got {self.method!r}")
        for name, n in (("k_lon", 4), ("k_lat", 4), ("k_vert", 2), ("k_spin", 2)):
            k = tuple(float(v) for v in np.ravel(getattr(self, name)))
            if len(k) != n or not all(math.isfinite(v) for v in k):
                raise ValueError(f"{name} must hold {n} finite numbers, got {k!r}")
            object.__setattr__(self, name, k)
        # The attitude gains must be stabilising (the nonlinear law divides by them).
        if not (self.k_lat[2] > 0 and self.k_lat[3] > 0 and self.k_lon[2] > 0 and self.k_lon[3] > 0):
            raise ValueError("attitude gains k2, k1 (k_lat[2:], k_lon[2:]) must be positive")


@dataclass(frozen=True)
class LoopReport:
    """One subsystem: designed poles and the eigenvalues of A − BK on its hover model [1/s]."""

    name: str
    designed_poles: np.ndarray
    closed_loop_poles: np.ndarray
    A_cl: np.ndarray


@dataclass(frozen=True)
class DesignReport:
    """Result of :func:`design`: gains, per-loop pole report, the settling-time predictions of the seed."""

    gains: QuadGains
    loops: tuple
    attitude_poles_roll: np.ndarray
    attitude_poles_pitch: np.ndarray
    inner_settling_time_s: float
    outer_settling_time_s: float

    def loop(self, name):
        for r in self.loops:
            if r.name == name:
                return r
        raise KeyError(name)


def _sort(poles):
    poles = np.asarray(poles, dtype=complex)
    return poles[np.lexsort((poles.imag, poles.real))]


def pole_placement_gains(params, spec):
    """Seed 001 pole-placement gains of all loops (module docstring) as :class:`QuadGains`."""
    ix, iy, iz = params.inertia_diag_kgm2
    g, m = params.g_mps2, params.mass_kg
    zeta, wn = spec.attitude.zeta, spec.attitude.omega_n_radps
    k4 = 1.0 / spec.position_time_constant_s
    tv = spec.velocity_time_constant_s

    def axis(inertia):
        k1 = 2.0 * zeta * wn * inertia
        k2 = wn * wn * inertia
        k3 = k2 / (g * tv)
        return k1, k2, k3

    k1x, k2x, k3x = axis(ix)
    k1y, k2y, k3y = axis(iy)
    za, wa = spec.altitude.zeta, spec.altitude.omega_n_radps
    zy, wy = spec.yaw.zeta, spec.yaw.omega_n_radps
    return QuadGains(
        method="pole_placement",
        k_lon=(-k3y * k4, -k3y, k2y, k1y),
        k_lat=(k3x * k4, k3x, k2x, k1x),
        k_vert=(m * wa * wa, 2.0 * za * wa * m),
        k_spin=(iz * wy * wy, 2.0 * zy * wy * iz),
    )


def lqr_gains(models, spec):
    """LQR gains (python-control ``lqr``) on the decoupled hover models; returns :class:`QuadGains`."""
    import control

    ks = {}
    for name in ("longitudinal", "lateral", "vertical", "spin"):
        model, w = getattr(models, name), getattr(spec, name)
        k, _, _ = control.lqr(model.A, model.B, w.Q, w.R)
        ks[name] = np.asarray(k).ravel()
    return QuadGains("lqr", ks["longitudinal"], ks["lateral"], ks["vertical"], ks["spin"])


def closed_loop(model, k):
    """A − B K of a one-input hover subsystem; ``k`` (n,)."""
    return model.A - model.B @ np.asarray(k, dtype=float).reshape(1, -1)


def design(plant, method, spec):
    """Design the gains and report the closed-loop eigenvalues of A − BK on the hover models.

    Parameters
    ----------
    plant : flight_sim.quadrotor.QuadrotorPlant
    method : "pole_placement" (spec: :class:`PolePlacementSpec`) or "lqr" (spec: :class:`LqrSpec`)

    Returns
    -------
    DesignReport
        For pole placement, a loop's ``designed_poles`` are the seed's targets: the attitude pair,
        −1/T_v and −1/T for the horizontal loops, the (ζ, ω_n) pairs for altitude and yaw.  For LQR
        they are the LQR closed-loop poles.  ``attitude_poles_roll/pitch`` are the eigenvalues of the
        (φ, p) / (θ, q) inner loops alone (exactly the attitude spec's poles under pole placement).
    """
    models = hover_models(plant)
    if method == "pole_placement":
        if not isinstance(spec, PolePlacementSpec):
            raise TypeError("pole_placement needs a PolePlacementSpec")
        gains = pole_placement_gains(plant.params, spec)
        att = spec.attitude.poles()
        horizontal = np.concatenate([att, [-1.0 / spec.velocity_time_constant_s, -1.0 / spec.position_time_constant_s]])
        designed = {"longitudinal": horizontal, "lateral": horizontal,
                    "vertical": spec.altitude.poles(), "spin": spec.yaw.poles()}
        inner_ts = spec.attitude.settling_time_s
        outer_ts = 5.0 * spec.position_time_constant_s
    elif method == "lqr":
        if not isinstance(spec, LqrSpec):
            raise TypeError("lqr needs an LqrSpec")
        gains = lqr_gains(models, spec)
        designed = None
        inner_ts = outer_ts = float("nan")
    else:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    loops = []
    for name, k in (("longitudinal", gains.k_lon), ("lateral", gains.k_lat),
                    ("vertical", gains.k_vert), ("spin", gains.k_spin)):
        a_cl = closed_loop(getattr(models, name), k)
        cl = _sort(np.linalg.eigvals(a_cl))
        loops.append(LoopReport(name, _sort(designed[name]) if designed else cl, cl, a_cl))
    # Inner attitude loops alone: states (φ, p) and (θ, q) are entries 2, 3 of the 4-state models.
    roll = _sort(np.linalg.eigvals(closed_loop(_sub(models.lateral, (2, 3)), gains.k_lat[2:])))
    pitch = _sort(np.linalg.eigvals(closed_loop(_sub(models.longitudinal, (2, 3)), gains.k_lon[2:])))
    if method == "lqr":
        slow = max(r.closed_loop_poles.real.max() for r in loops[:2])
        fast = max(roll.real.max(), pitch.real.max())
        inner_ts, outer_ts = 4.6 / -fast, 4.6 / -slow
    return DesignReport(gains, tuple(loops), roll, pitch, inner_ts, outer_ts)


def _sub(model, idx):
    from flight_sim.quadrotor_linear import LinearModel

    ix = np.array(idx)
    return LinearModel(model.A[np.ix_(ix, ix)], model.B[ix, :], tuple(model.x_names[i] for i in idx),
                       tuple(model.x_units[i] for i in idx), model.u_names, model.u_units)


# ----------------------------------------------------------------------------------------------
# Allocation with saturation priority.


def allocate(params, wrench):
    """Rotor thrusts [N] (4,) for a desired wrench [Z_c, L_c, M_c, N_c], respecting the thrust limits.

    Priority when the rotors saturate (attitude first):

    1. roll/pitch differential thrust ``M⁻¹ [0, L, M, 0]``; if its spread exceeds the thrust range it
       is scaled down (direction kept);
    2. the collective part ``M⁻¹ [Z, 0, 0, 0]`` is clipped to what is left of the range;
    3. the yaw part ``M⁻¹ [0, 0, 0, N]`` is scaled by the largest factor in [0, 1] that still fits.

    Within the limits the result is exactly ``M⁻¹ wrench``.
    """
    inv = params.mixer_inv
    lo, hi = params.thrust_min_n, params.thrust_max_n
    z, l, m, n = float(wrench[0]), float(wrench[1]), float(wrench[2]), float(wrench[3])
    f_att = [inv[i, 1] * l + inv[i, 2] * m for i in range(N_ROTORS)]
    spread = max(f_att) - min(f_att)
    if spread > hi - lo:
        s = (hi - lo) / spread
        f_att = [v * s for v in f_att]
    # Collective: f = f_att + z * c, c = inv[:, 0]; interval of z keeping every rotor in [lo, hi].
    z_lo, z_hi = -math.inf, math.inf
    for i in range(N_ROTORS):
        c = inv[i, 0]
        if c != 0.0:
            a, b = (lo - f_att[i]) / c, (hi - f_att[i]) / c
            if a > b:
                a, b = b, a
            z_lo, z_hi = max(z_lo, a), min(z_hi, b)
    if z_lo <= z_hi:
        z = min(max(z, z_lo), z_hi)
    f = [f_att[i] + inv[i, 0] * z for i in range(N_ROTORS)]
    # Yaw: largest β in [0, 1] with f + β n inv[:, 3] inside the limits.
    beta = 1.0
    for i in range(N_ROTORS):
        d = inv[i, 3] * n
        if d > 0.0 and f[i] + d > hi:
            beta = min(beta, max(0.0, (hi - f[i]) / d))
        elif d < 0.0 and f[i] + d < lo:
            beta = min(beta, max(0.0, (lo - f[i]) / d))
    return np.array([min(max(f[i] + beta * inv[i, 3] * n, lo), hi) for i in range(N_ROTORS)])


# ----------------------------------------------------------------------------------------------
# Setpoints and the discrete controller.


@dataclass(frozen=True)
class QuadSetpoint:
    """Position-hold setpoint: NED position [m] (3,) and heading ψ [rad]."""

    pos_ned_m: tuple
    yaw_rad: float = 0.0

    def __post_init__(self):
        p = tuple(float(v) for v in self.pos_ned_m)
        if len(p) != 3 or not all(math.isfinite(v) for v in p) or not math.isfinite(self.yaw_rad):
            raise ValueError(f"pos_ned_m must be 3 finite numbers [m] and yaw_rad finite, got {self.pos_ned_m!r}, {self.yaw_rad!r}")
        object.__setattr__(self, "pos_ned_m", p)

    def to_array(self):
        return np.array([*self.pos_ned_m, self.yaw_rad])

    @classmethod
    def from_array(cls, a):
        return cls(tuple(a[0:3]), float(a[3]))


@dataclass(frozen=True)
class AttitudeSetpoint:
    """Attitude-hold setpoint: roll φ, pitch θ, yaw ψ [rad] and NED down position z [m] (altitude hold)."""

    roll_rad: float
    pitch_rad: float
    yaw_rad: float
    z_ned_m: float

    def __post_init__(self):
        for name in ("roll_rad", "pitch_rad", "yaw_rad", "z_ned_m"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"{name} must be finite")


def _wrap(a):
    return (a + math.pi) % (2.0 * math.pi) - math.pi


class QuadrotorController:
    """Discrete cascaded autopilot: ``step(t, state, setpoint) -> rotor speed commands [rad/s] (4,)``.

    Memoryless (PD state feedback), so a call at any rate is valid; ``t`` [s] is accepted for the
    common controller interface.  After each call ``last_wrench_desired`` and ``last_wrench`` (the
    allocated, achievable one) hold [Z_c, L_c, M_c, N_c] and ``saturated`` tells whether they differ.

    Parameters
    ----------
    params : flight_sim.quadrotor.QuadrotorParams
    gains : QuadGains
    limits : ControlLimits
    """

    def __init__(self, params, gains, limits=ControlLimits()):
        self.params = params
        self.gains = gains
        self.limits = limits
        self.last_wrench_desired = np.zeros(4)
        self.last_wrench = np.zeros(4)
        self.saturated = False

    # The state is the plant's flat vector (the first 13 entries are used).
    def step(self, t, state, setpoint):
        """Rotor speed commands [rad/s] (4,) holding ``setpoint`` (:class:`QuadSetpoint`)."""
        s = state[:13].tolist() if isinstance(state, np.ndarray) else list(state[:13])
        xn, ye, zd, q0, q1, q2, q3, u, v, w, p, q, r = s
        phi, theta, psi, vn, ve, vd, ct, cp = _attitude_and_ned_velocity(q0, q1, q2, q3, u, v, w)
        xc, yc, zc = setpoint.pos_ned_m
        cpsi, spsi = math.cos(psi), math.sin(psi)
        ex, ey = xn - xc, ye - yc
        exh, eyh = cpsi * ex + spsi * ey, -spsi * ex + cpsi * ey
        uh, vh = cpsi * vn + spsi * ve, -spsi * vn + cpsi * ve
        lim = self.limits
        a0, a1, a2, a3 = self.gains.k_lat
        b0, b1, b2, b3 = self.gains.k_lon
        vmax, tilt = lim.max_speed_mps, lim.max_tilt_rad
        # Lateral: φ_c = −(K0 e + K1 v)/K2 = −(K1/K2)(v − v_c), v_c = −(K0/K1) e, both limited.
        if a1 != 0.0:
            vc = min(max(-a0 / a1 * eyh, -vmax), vmax)
            phi_c = -a1 / a2 * (vh - vc)
        else:
            phi_c = -a0 / a2 * eyh
        if b1 != 0.0:
            uc = min(max(-b0 / b1 * exh, -vmax), vmax)
            theta_c = -b1 / b2 * (uh - uc)
        else:
            theta_c = -b0 / b2 * exh
        phi_c = min(max(phi_c, -tilt), tilt)
        theta_c = min(max(theta_c, -tilt), tilt)
        return self._inner(phi, theta, psi, p, q, r, zd, vd, ct, cp, phi_c, theta_c, setpoint.yaw_rad, zc)

    def step_attitude(self, t, state, setpoint):
        """Rotor speed commands [rad/s] (4,) holding an :class:`AttitudeSetpoint` (inner loops only)."""
        s = state[:13].tolist() if isinstance(state, np.ndarray) else list(state[:13])
        xn, ye, zd, q0, q1, q2, q3, u, v, w, p, q, r = s
        phi, theta, psi, vn, ve, vd, ct, cp = _attitude_and_ned_velocity(q0, q1, q2, q3, u, v, w)
        return self._inner(phi, theta, psi, p, q, r, zd, vd, ct, cp,
                           setpoint.roll_rad, setpoint.pitch_rad, setpoint.yaw_rad, setpoint.z_ned_m)

    def _inner(self, phi, theta, psi, p, q, r, zd, vd, ct, cp, phi_c, theta_c, psi_c, zc):
        g = self.gains
        par = self.params
        lc = -g.k_lat[2] * (phi - phi_c) - g.k_lat[3] * p
        mc = -g.k_lon[2] * (theta - theta_c) - g.k_lon[3] * q
        nc = -g.k_spin[0] * _wrap(psi - psi_c) - g.k_spin[1] * r
        tilt = max(ct * cp, 0.5)  # thrust correction for the tilted rotor disk, limited at 60 deg
        # ΔZ_c = −(K0 e_z + K1 ż) = −K1 (ż − ż_c), ż_c = −(K0/K1) e_z limited to the climb/sink rate.
        c0, c1 = g.k_vert
        if c1 != 0.0:
            vz_max = self.limits.max_vertical_speed_mps
            vz_c = min(max(-c0 / c1 * (zd - zc), -vz_max), vz_max)
            dz = -c1 * (vd - vz_c)
        else:
            dz = -c0 * (zd - zc)
        zc_force = (-par.mass_kg * par.g_mps2 + dz) / tilt
        desired = (zc_force, lc, mc, nc)
        f = allocate(par, desired)
        self.last_wrench_desired = np.array(desired)
        self.last_wrench = par.mixer @ f
        self.saturated = not np.allclose(self.last_wrench, self.last_wrench_desired, rtol=1e-9, atol=1e-12)
        return np.sqrt(f / par.k_f)


def _attitude_and_ned_velocity(q0, q1, q2, q3, u, v, w):
    """(φ, θ, ψ) [rad], NED velocity [m/s], cos θ, cos φ from a unit quaternion and FRD velocity."""
    r11 = q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3
    r12 = 2.0 * (q1 * q2 + q0 * q3)
    r13 = 2.0 * (q1 * q3 - q0 * q2)
    r21 = 2.0 * (q1 * q2 - q0 * q3)
    r22 = q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3
    r23 = 2.0 * (q2 * q3 + q0 * q1)
    r31 = 2.0 * (q1 * q3 + q0 * q2)
    r32 = 2.0 * (q2 * q3 - q0 * q1)
    r33 = q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3
    theta = math.asin(min(1.0, max(-1.0, -r13)))
    phi = math.atan2(r23, r33)
    psi = math.atan2(r12, r11)
    vn = r11 * u + r21 * v + r31 * w
    ve = r12 * u + r22 * v + r32 * w
    vd = r13 * u + r23 * v + r33 * w
    return phi, theta, psi, vn, ve, vd, math.cos(theta), math.cos(phi)


# ----------------------------------------------------------------------------------------------
# Gains files (config/gains/quad_*.yaml).


@dataclass(frozen=True)
class GainsFile:
    """Everything a gains file defines: the selected method, both specs, the limits."""

    method: str
    pole_placement: PolePlacementSpec
    lqr: LqrSpec
    limits: ControlLimits

    def spec(self, method=None):
        return self.pole_placement if (method or self.method) == "pole_placement" else self.lqr


def _loop(reader, name):
    sec = reader.section(name)
    spec = LoopSpec(sec.number("zeta", min=0.0, max=2.0, min_exclusive=True),
                    sec.number("omega_n_radps", min=0.0, min_exclusive=True))
    sec.finish()
    return spec


def _bryson(reader, name, n):
    sec = reader.section(name)
    xs = sec.vector("max_state", n)
    for i, v in enumerate(xs):
        if v <= 0.0:
            raise sec.error(f"max_state[{i}]", f"{v!r} out of range (allowed: (0, inf))")
    umax = sec.number("max_input", min=0.0, min_exclusive=True)
    sec.finish()
    return BrysonWeights(tuple(xs), umax)


def load_gains(name_or_path):
    """Read and validate a quadrotor gains file (stem under config/gains or a path): :class:`GainsFile`.

    Errors are :class:`flight_sim.config.ConfigError` naming the file and key.
    """
    path = resolve(name_or_path, "gains")
    reader = ConfigReader.from_file(path)
    reader.raw("description", None)
    reader.raw("vehicle", None)
    method = reader.string("method", choices=METHODS)
    pp = reader.section("pole_placement")
    pp_spec = PolePlacementSpec(_loop(pp, "attitude"),
                                pp.number("velocity_time_constant_s", min=0.0, min_exclusive=True),
                                pp.number("position_time_constant_s", min=0.0, min_exclusive=True),
                                _loop(pp, "altitude"), _loop(pp, "yaw"))
    pp.finish()
    lq = reader.section("lqr")
    lqr_spec = LqrSpec(_bryson(lq, "longitudinal", 4), _bryson(lq, "lateral", 4),
                       _bryson(lq, "vertical", 2), _bryson(lq, "spin", 2))
    lq.finish()
    lim = reader.section("limits")
    limits = ControlLimits(lim.angle("max_tilt", min_deg=0.0, max_deg=80.0),
                           lim.number("max_speed_mps", min=0.0, min_exclusive=True),
                           lim.number("max_vertical_speed_mps", min=0.0, min_exclusive=True))
    if limits.max_tilt_rad <= 0.0:
        raise lim.error("max_tilt_deg", "must be positive")
    lim.finish()
    reader.finish()
    return GainsFile(method, pp_spec, lqr_spec, limits)


def controller_from_files(vehicle, gains_file=None, method=None):
    """Convenience: plant, controller and design report from a vehicle and gains file.

    ``gains_file`` defaults to ``quad_<vehicle name>``; ``method`` overrides the file's choice.
    Returns ``(plant, controller, report)``.
    """
    from flight_sim.quadrotor import QuadrotorPlant
    from flight_sim.vehicle import load_vehicle

    plant = load_vehicle(vehicle)
    if not isinstance(plant, QuadrotorPlant):
        raise ConfigError(vehicle, "type", "is not a quadrotor vehicle file")
    gf = load_gains(gains_file or f"quad_{plant.params.name}")
    chosen = method or gf.method
    if chosen not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {chosen!r}")
    report = design(plant, chosen, gf.spec(chosen))
    return plant, QuadrotorController(plant.params, report.gains, gf.limits), report
