"""The discrete quadrotor controller (:mod:`flight_control.quadrotor`): setpoints, the nonlinear
law's limits and :class:`QuadrotorController`, which drives the compiled kernels of
:mod:`flight_control.quadrotor.kernels`."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from flight_control.quadrotor.kernels import (
    C_FHI,
    C_FLO,
    C_G,
    C_KF,
    C_KLAT,
    C_KLON,
    C_KSPIN,
    C_KVERT,
    C_MASS,
    C_MINV,
    C_MIX,
    C_TILT,
    C_VMAX,
    C_VZMAX,
    MODE_ATTITUDE,
    MODE_POSITION,
    N_CPARAMS,
    closed_loop_run,
    control_law,
)
from flight_sim.settings import Setting, SettingGroup

if TYPE_CHECKING:
    from flight_control.quadrotor.design import QuadGains
    from flight_sim.quadrotor import QuadrotorPlant
    from flight_sim.quadrotor_params import QuadrotorParams

#: Limits of the nonlinear law (the gains files' ``limits`` section).  Tilt (0, 80] deg: 80 deg is
#: where the 1/(cos φ cos θ) thrust correction reaches 5.8 (33 at 80 deg on both axes); speeds
#: unbounded above.
LIMITS = SettingGroup(
    "quadrotor gains: limits",
    "Limits of the nonlinear law.",
    (
        Setting(
            "max_tilt_rad",
            "rad",
            "roll/pitch command limit",
            math.radians(30.0),
            min=0.0,
            min_exclusive=True,
            max=math.radians(80.0),
            file_key="max_tilt_deg",
        ),
        Setting(
            "max_speed_mps",
            "m/s",
            "horizontal speed command limit per heading-frame axis",
            2.0,
            min=0.0,
            min_exclusive=True,
        ),
        Setting(
            "max_vertical_speed_mps",
            "m/s",
            "vertical speed command limit (climb/sink)",
            1.5,
            min=0.0,
            min_exclusive=True,
        ),
    ),
)


@dataclass(frozen=True)
class ControlLimits:
    """Nonlinear-law limits (:data:`LIMITS`): tilt command [rad], horizontal speed command [m/s]
    per heading-frame axis, vertical speed command [m/s]."""

    max_tilt_rad: float = LIMITS["max_tilt_rad"].default
    max_speed_mps: float = LIMITS["max_speed_mps"].default
    max_vertical_speed_mps: float = LIMITS["max_vertical_speed_mps"].default

    def __post_init__(self) -> None:
        LIMITS.check(self)


@dataclass(frozen=True)
class QuadSetpoint:
    """Position-hold setpoint: NED position [m] (3,) and heading ψ [rad]."""

    pos_ned_m: tuple[float, ...]
    psi_rad: float = 0.0
    #: [x, y, z, ψ] as the kernels read it (made on construction).
    _array: npt.NDArray[np.float64] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        p = tuple(float(v) for v in self.pos_ned_m)
        if len(p) != 3 or not all(math.isfinite(v) for v in p) or not math.isfinite(self.psi_rad):
            raise ValueError(
                "pos_ned_m must be 3 finite numbers [m] and psi_rad finite, got "
                f"{self.pos_ned_m!r}, {self.psi_rad!r}"
            )
        object.__setattr__(self, "pos_ned_m", p)
        object.__setattr__(self, "_array", np.array([*p, float(self.psi_rad)]))

    def to_array(self) -> npt.NDArray[np.float64]:
        """[x, y, z] NED [m], ψ [rad]."""
        return self._array.copy()

    @classmethod
    def from_array(cls, a: Sequence[float] | npt.NDArray[np.float64]) -> QuadSetpoint:
        """Inverse of :meth:`to_array`."""
        return cls(tuple(a[0:3]), float(a[3]))


@dataclass(frozen=True)
class AttitudeSetpoint:
    """Attitude-hold setpoint: roll φ, pitch θ, yaw ψ [rad] and NED down position z [m] (altitude
    hold)."""

    phi_rad: float
    theta_rad: float
    psi_rad: float
    z_d_m: float
    #: [φ, θ, ψ, z] as the kernels read it (made on construction).
    _array: npt.NDArray[np.float64] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        for name in ("phi_rad", "theta_rad", "psi_rad", "z_d_m"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"{name} must be finite")
        object.__setattr__(
            self,
            "_array",
            np.array([self.phi_rad, self.theta_rad, self.psi_rad, self.z_d_m], dtype=float),
        )

    def to_array(self) -> npt.NDArray[np.float64]:
        """[φ, θ, ψ] [rad], z NED [m]."""
        return self._array.copy()


class QuadrotorController:
    """Discrete cascaded autopilot: ``step(t, state, setpoint) -> rotor speed commands [rad/s]
    (4,)``.

    Memoryless (PD state feedback), so a call at any rate is valid; ``t`` [s] is accepted for the
    common controller interface.  After each call ``last_wrench_desired`` and ``last_wrench`` (the
    allocated, achievable one) hold [Z_c, L_c, M_c, N_c] and ``saturated`` tells whether they
    differ.

    Parameters
    ----------
    params : flight_sim.quadrotor.QuadrotorParams
    gains : QuadGains
    limits : ControlLimits
    """

    def __init__(
        self, params: QuadrotorParams, gains: QuadGains, limits: ControlLimits = ControlLimits()
    ) -> None:
        self.params = params
        self.gains = gains
        self.limits = limits
        self._cp = self.kernel_params()
        self._out = np.zeros(12)

    def kernel_params(self) -> npt.NDArray[np.float64]:
        """The controller parameter vector (N_CPARAMS,) read by :func:`control_law` (C_*
        layout)."""
        g, lim, p = self.gains, self.limits, self.params
        cp = np.zeros(N_CPARAMS)
        cp[C_KLAT : C_KLAT + 4] = g.k_lat
        cp[C_KLON : C_KLON + 4] = g.k_lon
        cp[C_KVERT : C_KVERT + 2] = g.k_vert
        cp[C_KSPIN : C_KSPIN + 2] = g.k_spin
        cp[C_TILT], cp[C_VMAX], cp[C_VZMAX] = (
            lim.max_tilt_rad,
            lim.max_speed_mps,
            lim.max_vertical_speed_mps,
        )
        cp[C_MASS], cp[C_G], cp[C_KF] = p.mass_kg, p.g_mps2, p.k_f
        cp[C_FLO], cp[C_FHI] = p.thrust_min_n, p.thrust_max_n
        cp[C_MINV : C_MINV + 16] = p.mixer_inv.ravel()
        cp[C_MIX : C_MIX + 16] = p.mixer.ravel()
        return cp

    @property
    def last_wrench_desired(self) -> npt.NDArray[np.float64]:
        """[Z_c, L_c, M_c, N_c] the loops asked for at the last call [N, N m]."""
        return self._out[4:8].copy()

    @property
    def last_wrench(self) -> npt.NDArray[np.float64]:
        """[Z_c, L_c, M_c, N_c] the allocated rotor thrusts produce [N, N m]."""
        return self._out[8:12].copy()

    @property
    def saturated(self) -> bool:
        """True if the last allocation had to give up part of the desired wrench."""
        return not np.allclose(self._out[8:12], self._out[4:8], rtol=1e-9, atol=1e-12)

    def step(
        self, t: float, state: npt.ArrayLike, setpoint: QuadSetpoint
    ) -> npt.NDArray[np.float64]:
        """Rotor speed commands [rad/s] (4,) holding ``setpoint`` (:class:`QuadSetpoint`)."""
        control_law(_as_state(state), setpoint._array, MODE_POSITION, self._cp, self._out)
        return self._out[0:4].copy()

    def step_attitude(
        self, t: float, state: npt.ArrayLike, setpoint: AttitudeSetpoint
    ) -> npt.NDArray[np.float64]:
        """Rotor speed commands [rad/s] (4,) holding an :class:`AttitudeSetpoint` (inner loops
        only)."""
        control_law(_as_state(state), setpoint._array, MODE_ATTITUDE, self._cp, self._out)
        return self._out[0:4].copy()

    def run(
        self,
        plant: QuadrotorPlant,
        t0: float,
        x: npt.NDArray[np.float64],
        setpoint: QuadSetpoint | AttitudeSetpoint,
        dt: float,
        n_steps: int,
    ) -> npt.NDArray[np.float64]:
        """Fly ``n_steps`` closed-loop steps of dt [s] from t0 in one call
        (:func:`closed_loop_run`).

        ``x`` (17,) is advanced in place and returned; the plant's wind must be calm or constant.
        Identical to alternating :meth:`step` and ``plant.step``.
        """
        if not plant.wind_is_steady:
            raise ValueError(
                "run() needs a calm or constant wind; use step() with plant.step() for wind(t)"
            )
        if not (isinstance(x, np.ndarray) and x.dtype == np.float64 and x.shape == (17,)):
            raise ValueError(
                "x must be a float64 array of 17 entries (flight_sim.quadrotor.STATE_NAMES)"
            )
        mode = MODE_POSITION if isinstance(setpoint, QuadSetpoint) else MODE_ATTITUDE
        prm, work = plant.compiled_arrays()
        return closed_loop_run(
            float(t0),
            x,
            setpoint._array,
            mode,
            self._cp,
            prm,
            float(dt),
            int(n_steps),
            work,
            self._out,
        )


def _as_state(state: npt.ArrayLike) -> npt.NDArray[np.float64]:
    if isinstance(state, np.ndarray) and state.dtype == np.float64:
        return state
    return np.asarray(state, dtype=float)
