"""Offline closed-loop runner: nonlinear plant + discrete controllers at a fixed rate, no ROS.

Used by the nonlinear autopilot tests, the documentation plots and the controller-node acceptance
checks.  One frame of ``dt_s`` (default 0.01 s = 100 Hz):

1. measure the state (:func:`measure`: Euler angles, body rates, altitude, climb rate, airspeed);
2. the controller returns actuator commands (δe, δa, δr [rad], throttle [-]);
3. the plant's actuator model (position and rate limits,
   :class:`flight_sim.fixed_wing.ActuatorLimits`) turns commands into deflections, held constant
   over the frame (zero-order hold);
4. the plant advances one RK4 step of ``dt_s``.

So the measurement used at frame k is the state at t_k and the command acts on [t_k, t_k+1): a
one-frame computational delay is not modelled (the ROS nodes add their own).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from flight_control.autopilot import (
    AircraftMeasurement,
    AutopilotReference,
    ControlCommand,
    FixedWingAutopilot,
)
from flight_sim import frames
from flight_sim.integrate import RK4

if TYPE_CHECKING:
    from flight_control.autopilot import AutopilotGains
    from flight_sim.fixed_wing import FixedWingPlant
    from flight_sim.trim import TrimPoint

#: A controller of :func:`run`: ``(t_s, measurement, x) -> ControlCommand or array (4,)``.
Controller = Callable[
    [float, AircraftMeasurement, npt.NDArray[np.float64]], ControlCommand | npt.ArrayLike
]


def measure(plant: FixedWingPlant, x: npt.NDArray[np.float64]) -> AircraftMeasurement:
    """:class:`AircraftMeasurement` of the rigid-body state ``x`` (13,) (perfect sensors).

    Altitude h = −z_ned [m]; climb rate ḣ = −(R_B^E v_frd)_z [m/s]; airspeed from the plant's air
    data.
    """
    quat = x[3:7]
    phi, theta, psi = frames.euler_from_quat(quat)
    v_ned = frames.dcm_ned_from_frd(quat) @ x[7:10]
    air = plant.air_data(x)
    return AircraftMeasurement(
        theta_rad=float(theta),
        phi_rad=float(phi),
        psi_rad=float(psi),
        p_radps=float(x[10]),
        q_radps=float(x[11]),
        r_radps=float(x[12]),
        altitude_m=float(-x[2]),
        hdot_mps=float(-v_ned[2]),
        airspeed_mps=float(air.airspeed_mps),
        beta_rad=float(air.beta_rad),
    )


@dataclass(frozen=True)
class OfflineResult:
    """Time histories of one run (row k at t_k; the command row k acts on [t_k, t_k+1)).

    Attributes
    ----------
    t_s : (N,)            time [s]
    x : (N, 13)           rigid-body state
    euler_rad : (N, 3)    φ, θ, ψ [rad]
    controls : (N, 4)     deflections δe, δa, δr [rad], throttle [-] (after actuator limits)
    commands : (N, 4)     controller commands (before actuator limits)
    alpha_rad, beta_rad, airspeed_mps, altitude_m : (N,)
    """

    t_s: npt.NDArray[np.float64]
    x: npt.NDArray[np.float64]
    euler_rad: npt.NDArray[np.float64]
    controls: npt.NDArray[np.float64]
    commands: npt.NDArray[np.float64]
    alpha_rad: npt.NDArray[np.float64]
    beta_rad: npt.NDArray[np.float64]
    airspeed_mps: npt.NDArray[np.float64]
    altitude_m: npt.NDArray[np.float64]

    @property
    def phi_rad(self) -> npt.NDArray[np.float64]:
        """φ [rad] (N,)."""
        return self.euler_rad[:, 0]

    @property
    def theta_rad(self) -> npt.NDArray[np.float64]:
        """θ [rad] (N,)."""
        return self.euler_rad[:, 1]

    @property
    def psi_rad(self) -> npt.NDArray[np.float64]:
        """ψ [rad] (N,)."""
        return self.euler_rad[:, 2]

    def at(self, t_s: float) -> int:
        """Row index of the sample nearest ``t_s``."""
        return int(np.argmin(np.abs(self.t_s - t_s)))


def run(
    plant: FixedWingPlant,
    controller: Controller,
    x0: npt.ArrayLike,
    u0: npt.ArrayLike,
    duration_s: float,
    dt_s: float = 0.01,
    on_step: Callable[[float, npt.NDArray[np.float64]], object] | None = None,
) -> OfflineResult:
    """Fly ``plant`` under ``controller`` for ``duration_s`` [s] at ``dt_s`` [s].

    Parameters
    ----------
    plant : FixedWingPlant (``rhs``, ``post_step``, ``actuators``, ``air_data``)
    controller : callable ``(t_s, measurement, x) -> ControlCommand or array (4,)``
    x0 : (13,) initial state (copied); u0 : (4,) initial deflections (e.g. trim)
    on_step : callable ``(t_s, x)`` or None, called after each step (e.g. to inject a gust)

    Returns
    -------
    OfflineResult
    """
    if not (math.isfinite(dt_s) and dt_s > 0.0):
        raise ValueError(f"dt_s must be > 0, got {dt_s!r}")
    if not (math.isfinite(duration_s) and duration_s >= dt_s):
        raise ValueError(f"duration_s must be >= dt_s ({dt_s}), got {duration_s!r}")
    n = int(round(duration_s / dt_s)) + 1
    x = np.array(x0, dtype=float)
    u = np.array(u0, dtype=float)
    rk = RK4(plant.rhs, x.size, plant.post_step)
    xs = np.empty((n, x.size))
    us = np.empty((n, 4))
    cs = np.empty((n, 4))
    eul = np.empty((n, 3))
    aux = np.empty((n, 4))
    ts = np.arange(n, dtype=np.float64) * dt_s
    for k in range(n):
        t = ts[k]
        m = measure(plant, x)
        cmd = controller(t, m, x)
        cmd = cmd.to_array() if isinstance(cmd, ControlCommand) else np.asarray(cmd, dtype=float)
        u = plant.actuators.apply(cmd, u, dt_s)
        xs[k] = x
        us[k] = u
        cs[k] = cmd
        eul[k] = (m.phi_rad, m.theta_rad, m.psi_rad)
        air = plant.air_data(x)
        aux[k] = (air.alpha_rad, air.beta_rad, air.airspeed_mps, m.altitude_m)
        if k < n - 1:
            rk.step(t, x, u, dt_s)
            if on_step is not None:
                on_step(t + dt_s, x)
            if not np.all(np.isfinite(x)):
                raise FloatingPointError(f"state became non-finite at t = {t + dt_s:.2f} s")
    return OfflineResult(ts, xs, eul, us, cs, aux[:, 0], aux[:, 1], aux[:, 2], aux[:, 3])


def autopilot_controller(
    autopilot: FixedWingAutopilot,
    reference: AutopilotReference | Callable[[float], AutopilotReference],
) -> Controller:
    """Adapter: ``reference`` an :class:`AutopilotReference` or a callable ``t_s ->
    AutopilotReference``."""
    ref_fn: Callable[[float], AutopilotReference] = (
        reference if callable(reference) else (lambda t: reference)
    )

    def controller(t: float, m: AircraftMeasurement, x: npt.NDArray[np.float64]) -> ControlCommand:
        return autopilot.update(m, ref_fn(t))

    return controller


def fly_autopilot(
    plant: FixedWingPlant,
    gains: AutopilotGains,
    trim_point: TrimPoint,
    reference: AutopilotReference | Callable[[float], AutopilotReference],
    duration_s: float,
    yaw_damper: bool = True,
    airspeed_hold: bool = False,
    dt_s: float | None = None,
) -> tuple[OfflineResult, FixedWingAutopilot]:
    """Trimmed start + :class:`FixedWingAutopilot` with ``gains`` flying ``reference``.

    ``trim_point``: a :class:`flight_sim.trim.TrimPoint` (state and controls).  ``dt_s`` defaults
    to the gains' rate.  Returns ``(OfflineResult, autopilot)``.
    """
    dt_s = gains.dt_s if dt_s is None else dt_s
    trim_cmd = ControlCommand.from_array(trim_point.controls)
    ap = FixedWingAutopilot(gains, trim_cmd, yaw_damper=yaw_damper, airspeed_hold=airspeed_hold)
    res = run(
        plant,
        autopilot_controller(ap, reference),
        trim_point.state,
        trim_point.controls,
        duration_s,
        dt_s,
    )
    return res, ap


def step_metrics(
    t_s: npt.ArrayLike,
    y: npt.ArrayLike,
    y0: float,
    y_ref: float,
    settle_band: float,
    t_step_s: float = 0.0,
) -> dict[str, float]:
    """Overshoot [%], settling time [s after the step] and final error of a step from ``y0`` to
    ``y_ref``.

    Settling time: last time |y − y_ref| > ``settle_band`` (absolute, units of y), measured from
    the step; 0 if always inside, ``inf`` if still outside at the end.
    """
    t = np.asarray(t_s)
    y = np.asarray(y)
    amp = y_ref - y0
    after = t >= t_step_s
    rel = (y[after] - y0) / amp
    overshoot = max(0.0, 100.0 * (np.max(rel) - 1.0))
    outside = np.where(np.abs(y[after] - y_ref) > settle_band)[0]
    if outside.size == 0:
        ts = 0.0
    elif outside[-1] == after.sum() - 1:
        ts = math.inf
    else:
        ts = float(t[after][outside[-1] + 1] - t_step_s)
    return {
        "overshoot_pct": float(overshoot),
        "settling_time_s": ts,
        "final_error": float(y[-1] - y_ref),
    }


__all__ = [
    "measure",
    "run",
    "OfflineResult",
    "autopilot_controller",
    "fly_autopilot",
    "step_metrics",
    "AutopilotReference",
]
