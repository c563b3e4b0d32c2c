"""The autopilot loops (:mod:`flight_control.autopilot`): one class per loop, all with the same
interface.
Size: eight loop classes on one base (:class:`_Loop`: engage, hold, bumpless gain change); the
shared interface is the point of the module, so the loops stay side by side.

Each loop wraps one :class:`flight_control.pid.PID` built from its gains dataclass
(:mod:`flight_control.autopilot.gains`); the laws, sign conventions and the seed's values are in
the package docstring.
"""

from __future__ import annotations

import math
from typing import Any, ClassVar

from flight_control.autopilot.gains import (
    AirspeedHoldGains,
    AltitudeHoldGains,
    HeadingHoldGains,
    PitchHoldGains,
    PitchSASGains,
    RollGains,
    YawDamperGains,
    rate_limit,
)
from flight_control.filters import Washout
from flight_control.pid import PID, GainChange, PIDGains, apply_gain_changes
from flight_sim.aero.base import CONTROL_NAMES

#: Channel names (the actuator each loop finally drives), as in
#: :data:`flight_sim.aero.base.CONTROL_NAMES`.
ELEVATOR, AILERON, RUDDER, THROTTLE = CONTROL_NAMES


def _wrap_pi(a: float) -> float:
    """Angle wrapped to (−π, π] [rad]."""
    return -((-a + math.pi) % (2.0 * math.pi) - math.pi)


# --------------------------------------------------------------------------------------- loops
class _Loop:
    """Common machinery: one :class:`PID` built from the loop's gains, engage/disengage,
    set_gains."""

    CHANNEL: ClassVar[str] = ""
    OUTPUT: ClassVar[str] = ""
    GAINS: ClassVar[type[Any]]  # the loop's gains dataclass, set by each loop

    def __init__(self, gains: Any, dt_s: float) -> None:
        if not isinstance(gains, self.GAINS):
            raise TypeError(
                f"{type(self).__name__} needs {self.GAINS.__name__}, got {type(gains).__name__}"
            )
        self.gains: Any = gains
        self.trim = 0.0
        self.pid = PID(self._pid_gains(gains), dt_s)
        self.dt_s = self.pid.dt_s

    def _pid_gains(self, gains: Any) -> PIDGains:
        return gains.pid_gains(self.trim)

    @property
    def engaged(self) -> bool:
        return self.pid.engaged

    @property
    def output(self) -> float:
        """Last output (units of :attr:`OUTPUT`)."""
        return self.pid.output

    def reset(self, output: float = 0.0) -> None:
        """Clear all memories; hold ``output`` (e.g. the trim deflection)."""
        self.pid.reset(output)

    def disengage(self) -> None:
        self.pid.disengage()

    def hold(self, output: float) -> None:
        """While disengaged: the output that the actuator has (manual command)."""
        self.pid.hold(output)

    def set_trim(self, trim: float) -> GainChange:
        """Centre the output limits on ``trim`` (the trim value of :attr:`OUTPUT`)."""
        if not math.isfinite(float(trim)):
            return GainChange(False, f"trim must be finite, got {trim!r}")
        self.trim = float(trim)
        return self.pid.set_gains(self._pid_gains(self.gains))

    def set_gains(self, **changes: Any) -> GainChange:
        """Change gain fields by name (validated); returns :class:`GainChange` (refused: nothing
        changes)."""
        new, reason = apply_gain_changes(self.gains, changes)
        if new is None:
            return GainChange(False, reason or "")
        try:
            pid_gains = self._pid_gains(new)
        except ValueError as exc:
            return GainChange(False, str(exc))
        res = self.pid.set_gains(pid_gains)
        if res:
            self.gains = new
        return res


class PitchHold(_Loop):
    """Pitch-attitude hold, P/PI/PID (seed 001).  ``update(theta_rad, theta_ref_rad,
    theta_rate_radps)``.

    The derivative term uses the measured θ̇ = q cos φ − r sin φ [rad/s] when given (no numerical
    differentiation; same J(s) on the linear model where θ̇ = q), else a filtered difference of −θ.
    Returns δe [rad].
    """

    CHANNEL = ELEVATOR
    OUTPUT = "elevator_rad"
    GAINS = PitchHoldGains

    def update(
        self, theta_rad: float, theta_ref_rad: float, theta_rate_radps: float | None = None
    ) -> float:
        return self.pid.update(theta_rad, theta_ref_rad, theta_rate_radps)

    def engage(
        self,
        theta_rad: float,
        theta_ref_rad: float,
        elevator_rad: float | None = None,
        theta_rate_radps: float | None = None,
    ) -> None:
        self.pid.engage(theta_rad, theta_ref_rad, elevator_rad, theta_rate_radps)


class PitchSAS(_Loop):
    """θ/q stability augmentation δe = δe_trim − k_θ (θ − θ_r) − k_q q (seed 001); returns δe
    [rad]."""

    CHANNEL = ELEVATOR
    OUTPUT = "elevator_rad"
    GAINS = PitchSASGains

    def update(self, theta_rad: float, q_radps: float, theta_ref_rad: float = 0.0) -> float:
        return self.pid.update(theta_rad, theta_ref_rad, q_radps)

    def engage(
        self,
        theta_rad: float,
        q_radps: float,
        theta_ref_rad: float = 0.0,
        elevator_rad: float | None = None,
    ) -> None:
        self.pid.engage(theta_rad, theta_ref_rad, elevator_rad, q_radps)


class YawDamper(_Loop):
    """Washout yaw damper δr = δr_trim − k_r W(s) r (seed 001); ``update(r_radps)`` returns δr
    [rad].

    With ``washout_omega0_radps = 0`` the law is the seed's first design δr = −k_r r, which holds a
    rudder deflection −k_r r through a steady turn (the rudder "fights" the turn).
    """

    CHANNEL = RUDDER
    OUTPUT = "rudder_rad"
    GAINS = YawDamperGains

    def __init__(self, gains: YawDamperGains, dt_s: float) -> None:
        super().__init__(gains, dt_s)
        self._r_last = 0.0
        self._make_washout()

    def _make_washout(self) -> None:
        w0 = self.gains.washout_omega0_radps
        self.washout: Washout | None = Washout(w0, self.dt_s) if w0 > 0.0 else None

    def _filter(self, r_radps: float) -> float:
        self._r_last = float(r_radps)
        return self.washout.update(r_radps) if self.washout is not None else float(r_radps)

    def _signal(self, r_radps: float, beta_rad: float) -> float:
        # δr = bias − k_r (W r) − k_β β  =  bias + k_r (0 − s), s = W r + (k_β/k_r) β
        s = self._filter(r_radps)
        if self.gains.k_beta:
            s += self.gains.k_beta / self.gains.k_r * float(beta_rad)
        return s

    def update(self, r_radps: float, beta_rad: float = 0.0) -> float:
        """δr [rad] from the yaw rate r [rad/s] (and sideslip β [rad] when k_β > 0)."""
        return self.pid.update(self._signal(r_radps, beta_rad), 0.0)

    def engage(
        self, r_radps: float, rudder_rad: float | None = None, beta_rad: float = 0.0
    ) -> None:
        """Bumpless: the washout starts in its steady state for the present r (output 0)."""
        if self.washout is not None:
            self.washout.reset(r_radps)
        self.pid.engage(self._signal(r_radps, beta_rad), 0.0, rudder_rad)

    def reset(self, output: float = 0.0) -> None:
        super().reset(output)
        if self.washout is not None:
            self.washout.reset(0.0)

    def set_gains(self, **changes: Any) -> GainChange:
        old_w0 = self.gains.washout_omega0_radps
        res = super().set_gains(**changes)
        if res and self.gains.washout_omega0_radps != old_w0:
            last = self.washout.output if self.washout is not None else self._r_last
            self._make_washout()
            now = 0.0
            if self.washout is not None:
                self.washout.reset(self._r_last)  # steady state for the present r: output 0
            else:
                now = self._r_last
            # keep δr continuous: the filtered signal jumped from `last` to `now`; the difference
            # fades out (PID transfer term), so no rudder offset stays
            self.pid.start_transfer(self.pid.transfer - self.gains.k_r * (last - now))
        return res


class RollRateLoop(_Loop):
    """Inner roll loop δa = δa_trim + k_p (p_r − p) (seed 001); ``update(p_radps, p_ref_radps)`` →
    δa [rad]."""

    CHANNEL = AILERON
    OUTPUT = "aileron_rad"
    GAINS = RollGains

    def _pid_gains(self, g: RollGains) -> PIDGains:
        return PIDGains(
            kp=g.k_p,
            output_min=self.trim - g.aileron_limit_rad,
            output_max=self.trim + g.aileron_limit_rad,
            rate_limit_per_s=rate_limit(g.aileron_rate_radps),
        )

    def update(self, p_radps: float, p_ref_radps: float) -> float:
        return self.pid.update(p_radps, p_ref_radps)

    def engage(self, p_radps: float, p_ref_radps: float, aileron_rad: float | None = None) -> None:
        self.pid.engage(p_radps, p_ref_radps, aileron_rad)


class RollAttitudeLoop(_Loop):
    """Outer roll loop p_r = k_φ (φ_r − φ) [+ k_iφ ∫(φ_r − φ)], |p_r| ≤ p_ref_limit (seed 001);
    returns p_r [rad/s]."""

    CHANNEL = AILERON
    OUTPUT = "p_ref_radps"
    GAINS = RollGains

    def _pid_gains(self, g: RollGains) -> PIDGains:
        return PIDGains(
            kp=g.k_phi,
            ki_per_s=g.ki_phi_per_s2,
            output_min=-g.p_ref_limit_radps,
            output_max=g.p_ref_limit_radps,
            anti_windup="clamp",
        )

    def update(self, phi_rad: float, phi_ref_rad: float, inner_saturated: bool = False) -> float:
        """``inner_saturated``: the aileron loop is at a limit, so the integrator is frozen
        (anti-windup)."""
        return self.pid.update(phi_rad, phi_ref_rad, hold_integral=inner_saturated)

    def engage(self, phi_rad: float, phi_ref_rad: float) -> None:
        """The outer loop carries no memory: engaging starts from the plain law, limited to
        ±p_ref_limit (no bias, no transfer: the inner loop does the bumpless transfer)."""
        self.pid.engage(phi_rad, phi_ref_rad, neutral=0.0, fade=False)


class RollAutopilot:
    """Outer φ loop on the inner p loop; ``update(phi_rad, p_radps, phi_ref_rad)`` → δa [rad].

    φ_r is clipped to ±``phi_ref_limit_rad`` before the outer loop.
    """

    CHANNEL: ClassVar[str] = AILERON
    OUTPUT: ClassVar[str] = "aileron_rad"
    GAINS: ClassVar[type[Any]] = RollGains

    def __init__(self, gains: RollGains, dt_s: float) -> None:
        self.outer = RollAttitudeLoop(gains, dt_s)
        self.inner = RollRateLoop(gains, dt_s)
        self.dt_s = self.inner.dt_s

    @property
    def gains(self) -> RollGains:
        return self.inner.gains

    @property
    def engaged(self) -> bool:
        return self.inner.engaged

    @property
    def output(self) -> float:
        return self.inner.output

    @property
    def p_ref_radps(self) -> float:
        return self.outer.output

    def update(self, phi_rad: float, p_radps: float, phi_ref_rad: float) -> float:
        lim = self.gains.phi_ref_limit_rad
        p_ref = self.outer.update(
            phi_rad, min(max(phi_ref_rad, -lim), lim), self.inner.pid.saturated
        )
        return self.inner.update(p_radps, p_ref)

    def engage(
        self, phi_rad: float, p_radps: float, phi_ref_rad: float, aileron_rad: float | None = None
    ) -> None:
        """Bumpless: the first δa is ``aileron_rad``; the inner loop then moves from it toward
        k_p (p_r − p) with p_r the outer law's *limited* output (a transfer term fading over
        ``transfer_time_s``, :mod:`flight_control.pid`), i.e. toward φ_r."""
        lim = self.gains.phi_ref_limit_rad
        phi_ref_rad = min(max(phi_ref_rad, -lim), lim)
        self.outer.engage(phi_rad, phi_ref_rad)
        self.inner.engage(p_radps, self.outer.output, aileron_rad)

    def disengage(self) -> None:
        self.outer.disengage()
        self.inner.disengage()

    def hold(self, aileron_rad: float) -> None:
        self.inner.hold(aileron_rad)

    def reset(self, output: float = 0.0) -> None:
        self.outer.reset(0.0)
        self.inner.reset(output)

    def set_trim(self, trim: float) -> GainChange:
        return self.inner.set_trim(trim)

    def set_gains(self, **changes: Any) -> GainChange:
        new, reason = apply_gain_changes(self.inner.gains, changes)
        if new is None:
            return GainChange(False, reason or "")
        res = self.outer.set_gains(**changes)
        if res:
            res = self.inner.set_gains(**changes)
        return res


class AltitudeHold(_Loop):
    """Altitude hold on top of pitch hold; ``update(h_m, h_ref_m, hdot_mps)`` → θ_r [rad]
    (limited)."""

    CHANNEL = ELEVATOR
    OUTPUT = "theta_ref_rad"
    GAINS = AltitudeHoldGains

    def _pid_gains(self, g: AltitudeHoldGains) -> PIDGains:
        return PIDGains(
            kp=g.k_h_radpm,
            ki_per_s=g.ki_h_radpm_s,
            kd_s=g.k_hdot_radpmps,
            output_min=g.theta_ref_min_rad,
            output_max=g.theta_ref_max_rad,
            anti_windup="clamp",
        )

    def update(self, h_m: float, h_ref_m: float, hdot_mps: float) -> float:
        return self.pid.update(h_m, h_ref_m, hdot_mps)

    def engage(self, h_m: float, h_ref_m: float, hdot_mps: float, theta_ref_rad: float) -> None:
        """Bumpless: the first θ_r equals ``theta_ref_rad`` (normally the present θ, which is also
        the law's neutral); it then moves toward the law's value, i.e. toward h_r, over
        ``transfer_time_s``."""
        self.pid.engage(h_m, h_ref_m, theta_ref_rad, hdot_mps)


class HeadingHold(_Loop):
    """Heading hold on top of the roll autopilot; ``update(psi_rad, psi_ref_rad)`` → φ_r [rad]
    (limited).

    The error is wrapped to (−π, π], so the aircraft turns the short way.
    """

    CHANNEL = AILERON
    OUTPUT = "phi_ref_rad"
    GAINS = HeadingHoldGains

    def _pid_gains(self, g: HeadingHoldGains) -> PIDGains:
        return PIDGains(
            kp=g.k_psi,
            ki_per_s=g.ki_psi_per_s,
            output_min=-g.phi_ref_limit_rad,
            output_max=g.phi_ref_limit_rad,
        )

    def update(self, psi_rad: float, psi_ref_rad: float) -> float:
        return self.pid.update(0.0, _wrap_pi(psi_ref_rad - psi_rad))

    def engage(self, psi_rad: float, psi_ref_rad: float, phi_ref_rad: float | None = None) -> None:
        """Bumpless: the first φ_r is ``phi_ref_rad`` (normally the present bank; default the plain
        law); it then moves to k_ψ wrap(ψ_r − ψ) over ``transfer_time_s``.  The law's neutral is
        wings level (a bank held as a bias would turn for ever)."""
        e = _wrap_pi(psi_ref_rad - psi_rad)
        if phi_ref_rad is None:
            self.pid.engage(0.0, e, neutral=0.0, fade=False)
        else:
            self.pid.engage(0.0, e, phi_ref_rad, neutral=0.0)


class AirspeedHold(_Loop):
    """Auto-throttle; ``update(airspeed_mps, airspeed_ref_mps)`` → throttle [0, 1]."""

    CHANNEL = THROTTLE
    OUTPUT = "throttle"
    GAINS = AirspeedHoldGains

    def _pid_gains(self, g: AirspeedHoldGains) -> PIDGains:
        return PIDGains(
            kp=g.k_v_per_mps,
            ki_per_s=g.ki_v_per_m,
            output_min=0.0,
            output_max=1.0,
            anti_windup="clamp",
        )

    def update(self, airspeed_mps: float, airspeed_ref_mps: float) -> float:
        return self.pid.update(airspeed_mps, airspeed_ref_mps)

    def engage(
        self, airspeed_mps: float, airspeed_ref_mps: float, throttle: float | None = None
    ) -> None:
        self.pid.engage(airspeed_mps, airspeed_ref_mps, throttle)


#: Every loop class, for contract tests and for the node engineer.
LOOP_CLASSES: tuple[type[Any], ...] = (
    PitchHold,
    PitchSAS,
    YawDamper,
    RollRateLoop,
    RollAttitudeLoop,
    RollAutopilot,
    AltitudeHold,
    HeadingHold,
    AirspeedHold,
)
