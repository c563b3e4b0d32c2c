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
from flight_sim.quadrotor import N_ROTORS, jit, quad_rk4_step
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
    """The model on the states at positions ``idx`` (all inputs kept)."""
    return model.submodel([model.x_names[i] for i in idx])


# ----------------------------------------------------------------------------------------------
# Kernels (plain Python on float64 arrays, compiled by numba when available; ``*_py`` = reference).

#: Layout of the controller parameter vector (:meth:`QuadrotorController.kernel_params`).
C_KLAT, C_KLON, C_KVERT, C_KSPIN = 0, 4, 8, 10
C_TILT, C_VMAX, C_VZMAX, C_MASS, C_G, C_KF, C_FLO, C_FHI = range(12, 20)
C_MINV = 20  # 16 entries: M⁻¹ row-major (rows rotors, columns Z_c, L_c, M_c, N_c)
C_MIX = 36  # 16 entries: M row-major
N_CPARAMS = 52
#: Modes of :func:`control_law`: position hold (setpoint x, y, z [m], ψ [rad]) or attitude hold
#: (setpoint φ, θ, ψ [rad], z [m]).
MODE_POSITION, MODE_ATTITUDE = 0, 1


def allocate_py(minv, lo, hi, z, l, m, n, f):
    """Prioritised allocation (see :func:`allocate`) into ``f`` (4,); ``minv`` (16,) M⁻¹ row-major."""
    fmin = 1e300
    fmax = -1e300
    for i in range(4):
        f[i] = minv[4 * i + 1] * l + minv[4 * i + 2] * m
        fmin = min(fmin, f[i])
        fmax = max(fmax, f[i])
    spread = fmax - fmin
    if spread > hi - lo:
        s = (hi - lo) / spread
        for i in range(4):
            f[i] *= s
    z_lo = -1e300
    z_hi = 1e300
    for i in range(4):
        c = minv[4 * i]
        if c != 0.0:
            a = (lo - f[i]) / c
            b = (hi - f[i]) / c
            if a > b:
                a, b = b, a
            z_lo = max(z_lo, a)
            z_hi = min(z_hi, b)
    if z_lo <= z_hi:
        z = min(max(z, z_lo), z_hi)
    for i in range(4):
        f[i] += minv[4 * i] * z
    beta = 1.0
    for i in range(4):
        d = minv[4 * i + 3] * n
        if d > 0.0 and f[i] + d > hi:
            beta = min(beta, max(0.0, (hi - f[i]) / d))
        elif d < 0.0 and f[i] + d < lo:
            beta = min(beta, max(0.0, (lo - f[i]) / d))
    for i in range(4):
        f[i] = min(max(f[i] + beta * minv[4 * i + 3] * n, lo), hi)
    return f


def attitude_and_ned_velocity_py(q0, q1, q2, q3, u, v, w):
    """(φ, θ, ψ) [rad], NED velocity (ẋ, ẏ, ż) [m/s], cos θ, cos φ from a unit quaternion [w, x, y, z]
    (FRD from NED) and the FRD velocity [m/s]."""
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


allocate_kernel = jit(allocate_py)
attitude_and_ned_velocity = jit(attitude_and_ned_velocity_py)


def _control_law_src(x, sp, mode, cp, out):
    """Autopilot output for state ``x`` (≥13,) and setpoint ``sp`` (4,) in ``mode``.

    Writes ``out`` (12,): rotor speed commands [rad/s] (0:4), desired wrench [Z_c, L_c, M_c, N_c]
    (4:8) and the allocated wrench M f (8:12).  Module docstring: the laws and limits.
    """
    phi, theta, psi, vn, ve, vd, ct, cph = attitude_and_ned_velocity(x[3], x[4], x[5], x[6], x[7], x[8], x[9])
    p = x[10]
    q = x[11]
    r = x[12]
    a2 = cp[C_KLAT + 2]
    b2 = cp[C_KLON + 2]
    tilt = cp[C_TILT]
    if mode == MODE_POSITION:
        cpsi = math.cos(psi)
        spsi = math.sin(psi)
        ex = x[0] - sp[0]
        ey = x[1] - sp[1]
        exh = cpsi * ex + spsi * ey
        eyh = -spsi * ex + cpsi * ey
        uh = cpsi * vn + spsi * ve
        vh = -spsi * vn + cpsi * ve
        vmax = cp[C_VMAX]
        # φ_c = −(K0 e + K1 v)/K2 = −(K1/K2)(v − v_c), v_c = −(K0/K1) e, both limited.
        a0 = cp[C_KLAT]
        a1 = cp[C_KLAT + 1]
        if a1 != 0.0:
            vc = min(max(-a0 / a1 * eyh, -vmax), vmax)
            phi_c = -a1 / a2 * (vh - vc)
        else:
            phi_c = -a0 / a2 * eyh
        b0 = cp[C_KLON]
        b1 = cp[C_KLON + 1]
        if b1 != 0.0:
            uc = min(max(-b0 / b1 * exh, -vmax), vmax)
            theta_c = -b1 / b2 * (uh - uc)
        else:
            theta_c = -b0 / b2 * exh
        phi_c = min(max(phi_c, -tilt), tilt)
        theta_c = min(max(theta_c, -tilt), tilt)
        psi_c = sp[3]
        z_c = sp[2]
    else:
        phi_c = sp[0]
        theta_c = sp[1]
        psi_c = sp[2]
        z_c = sp[3]
    lc = -a2 * (phi - phi_c) - cp[C_KLAT + 3] * p
    mc = -b2 * (theta - theta_c) - cp[C_KLON + 3] * q
    epsi = (psi - psi_c + math.pi) % (2.0 * math.pi) - math.pi
    nc = -cp[C_KSPIN] * epsi - cp[C_KSPIN + 1] * r
    # ΔZ_c = −(K0 e_z + K1 ż) = −K1 (ż − ż_c), ż_c = −(K0/K1) e_z limited; thrust / (cos φ cos θ).
    c0 = cp[C_KVERT]
    c1 = cp[C_KVERT + 1]
    ez = x[2] - z_c
    if c1 != 0.0:
        vzm = cp[C_VZMAX]
        vz_c = min(max(-c0 / c1 * ez, -vzm), vzm)
        dz = -c1 * (vd - vz_c)
    else:
        dz = -c0 * ez
    zc = (-cp[C_MASS] * cp[C_G] + dz) / max(ct * cph, 0.5)
    out[4] = zc
    out[5] = lc
    out[6] = mc
    out[7] = nc
    f = out[0:4]
    allocate_kernel(cp[C_MINV:C_MINV + 16], cp[C_FLO], cp[C_FHI], zc, lc, mc, nc, f)
    for j in range(4):
        acc = 0.0
        for i in range(4):
            acc += cp[C_MIX + 4 * j + i] * f[i]
        out[8 + j] = acc
    inv_kf = 1.0 / cp[C_KF]
    for i in range(4):
        f[i] = math.sqrt(f[i] * inv_kf)
    return out


#: The control law as interpreted Python (its two helpers are the compiled kernels when numba is present).
control_law_py = _control_law_src
#: The control law used by :class:`QuadrotorController` (compiled and cached when numba is available).
control_law = jit(_control_law_src)


def _closed_loop_run_src(t0, x, sp, mode, cp, prm, dt, n_steps, work, out):
    """``n_steps`` closed-loop steps (control law, then one RK4 plant step) from t0 [s]; x in place."""
    t = t0
    for _ in range(n_steps):
        control_law(x, sp, mode, cp, out)
        quad_rk4_step(t, x, out[0:4], prm, dt, work)
        t += dt
    return x


#: Fused closed loop (compiled when numba is available): the same calls as
#: ``QuadrotorController.step`` followed by ``QuadrotorPlant.step``, without the interpreter between them.
closed_loop_run = jit(_closed_loop_run_src)


def allocate(params, wrench):
    """Rotor thrusts [N] (4,) for a desired wrench [Z_c, L_c, M_c, N_c], respecting the thrust limits.

    Priority when the rotors saturate (attitude first):

    1. roll/pitch differential thrust ``M⁻¹ [0, L, M, 0]``; if its spread exceeds the thrust range it
       is scaled down (direction kept);
    2. the collective part ``M⁻¹ [Z, 0, 0, 0]`` is clipped to what is left of the range;
    3. the yaw part ``M⁻¹ [0, 0, 0, N]`` is scaled by the largest factor in [0, 1] that still fits.

    Within the limits the result is exactly ``M⁻¹ wrench``.
    """
    f = np.empty(N_ROTORS)
    w = [float(v) for v in wrench]
    return allocate_kernel(np.ascontiguousarray(params.mixer_inv.ravel()), params.thrust_min_n,
                           params.thrust_max_n, w[0], w[1], w[2], w[3], f)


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
        object.__setattr__(self, "_array", np.array([*p, float(self.yaw_rad)]))

    def to_array(self):
        """[x, y, z] NED [m], ψ [rad]."""
        return self._array.copy()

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
        object.__setattr__(self, "_array", np.array([self.roll_rad, self.pitch_rad, self.yaw_rad, self.z_ned_m], dtype=float))

    def to_array(self):
        """[φ, θ, ψ] [rad], z NED [m]."""
        return self._array.copy()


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
        self._cp = self.kernel_params()
        self._out = np.zeros(12)

    def kernel_params(self):
        """The controller parameter vector (N_CPARAMS,) read by :func:`control_law` (C_* layout)."""
        g, lim, p = self.gains, self.limits, self.params
        cp = np.zeros(N_CPARAMS)
        cp[C_KLAT:C_KLAT + 4] = g.k_lat
        cp[C_KLON:C_KLON + 4] = g.k_lon
        cp[C_KVERT:C_KVERT + 2] = g.k_vert
        cp[C_KSPIN:C_KSPIN + 2] = g.k_spin
        cp[C_TILT], cp[C_VMAX], cp[C_VZMAX] = lim.max_tilt_rad, lim.max_speed_mps, lim.max_vertical_speed_mps
        cp[C_MASS], cp[C_G], cp[C_KF] = p.mass_kg, p.g_mps2, p.k_f
        cp[C_FLO], cp[C_FHI] = p.thrust_min_n, p.thrust_max_n
        cp[C_MINV:C_MINV + 16] = p.mixer_inv.ravel()
        cp[C_MIX:C_MIX + 16] = p.mixer.ravel()
        return cp

    @property
    def last_wrench_desired(self):
        """[Z_c, L_c, M_c, N_c] the loops asked for at the last call [N, N m]."""
        return self._out[4:8].copy()

    @property
    def last_wrench(self):
        """[Z_c, L_c, M_c, N_c] the allocated rotor thrusts produce [N, N m]."""
        return self._out[8:12].copy()

    @property
    def saturated(self):
        """True if the last allocation had to give up part of the desired wrench."""
        return not np.allclose(self._out[8:12], self._out[4:8], rtol=1e-9, atol=1e-12)

    def step(self, t, state, setpoint):
        """Rotor speed commands [rad/s] (4,) holding ``setpoint`` (:class:`QuadSetpoint`)."""
        control_law(_as_state(state), setpoint._array, MODE_POSITION, self._cp, self._out)
        return self._out[0:4].copy()

    def step_attitude(self, t, state, setpoint):
        """Rotor speed commands [rad/s] (4,) holding an :class:`AttitudeSetpoint` (inner loops only)."""
        control_law(_as_state(state), setpoint._array, MODE_ATTITUDE, self._cp, self._out)
        return self._out[0:4].copy()

    def run(self, plant, t0, x, setpoint, dt, n_steps):
        """Fly ``n_steps`` closed-loop steps of dt [s] from t0 in one call (:func:`closed_loop_run`).

        ``x`` (17,) is advanced in place and returned; the plant's wind must be calm or constant.
        Identical to alternating :meth:`step` and ``plant.step``.
        """
        if plant._wind_fn is not None:
            raise ValueError("run() needs a calm or constant wind; use step() with plant.step() for wind(t)")
        if not (isinstance(x, np.ndarray) and x.dtype == np.float64 and x.shape == (17,)):
            raise ValueError("x must be a float64 array of 17 entries (flight_sim.quadrotor.STATE_NAMES)")
        mode = MODE_POSITION if isinstance(setpoint, QuadSetpoint) else MODE_ATTITUDE
        return closed_loop_run(float(t0), x, setpoint._array, mode, self._cp, plant._prm, float(dt), int(n_steps),
                               plant._work, self._out)


def _as_state(state):
    if isinstance(state, np.ndarray) and state.dtype == np.float64:
        return state
    return np.asarray(state, dtype=float)


def _attitude_and_ned_velocity(q0, q1, q2, q3, u, v, w):
    """Python access to :func:`attitude_and_ned_velocity` (for analysis and tests)."""
    return attitude_and_ned_velocity_py(float(q0), float(q1), float(q2), float(q3), float(u), float(v), float(w))


# ----------------------------------------------------------------------------------------------
# Gains files (config/gains/quad_*.yaml).


@dataclass(frozen=True)
class GainsFile:
    """Everything a gains file defines: the selected method, both specs, the limits, the vehicle it is for."""

    method: str
    pole_placement: PolePlacementSpec
    lqr: LqrSpec
    limits: ControlLimits
    vehicle: str = None
    file: str = None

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
    vehicle = reader.string("vehicle", None) if reader.has("vehicle") else None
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
    return GainsFile(method, pp_spec, lqr_spec, limits, vehicle, str(path))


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
    if gf.vehicle is not None and gf.vehicle != plant.params.name:
        raise ConfigError(gf.file, "vehicle", f"gains are for {gf.vehicle!r}, not for vehicle {plant.params.name!r}")
    chosen = method or gf.method
    if chosen not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {chosen!r}")
    report = design(plant, chosen, gf.spec(chosen))
    return plant, QuadrotorController(plant.params, report.gains, gf.limits), report
