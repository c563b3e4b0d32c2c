"""State estimate from the sensor topics (docs/sensors.md, "Closing the loops on sensors"): what
a controller node uses instead of the truth with ``state_source:=sensors``.  Control core: no ROS.

* **Attitude**: a complementary filter on the quaternion with gyro-bias estimation (Mahony, Hamel
  & Pflimlin, "Nonlinear complementary filters on the special orthogonal group", IEEE TAC 53(5),
  2008, eq. 13): q̇ = ½ q ⊗ (ω_gyro − b̂ + k_p e), b̂̇ = −k_i e, with the error
  e = d_meas × d_pred + e_ψ d_pred.  d_meas is the measured direction of gravity in FRD, corrected
  for the vehicle's acceleration (the specific force of a coordinated turn points along the body
  z axis, not along gravity): d = normalize(a_kin − f), a_kin = ω × V_air + c, with V_air =
  V (cos α cos β, sin β, sin α cos β) from the pitot and the vanes and c (FRD) the low-passed
  difference between the GNSS acceleration (difference of fixes, rotated into FRD) and
  ω × V_air over the same samples (what ω × V_air misses: a rate bias b times V, dV/dt).
  d_pred = R_E^B e_down.
  Measured on the 747 scenario: the GNSS acceleration alone lags 0.15 s (latency and difference)
  and put 1-3° into φ and ψ in the roll-in; ω × V_air alone turns the ADIS16470's 1σ yaw-rate
  bias into 1.6° of bank at 236 m/s, and with the bias estimate inside it the loop went
  unstable.
  e_ψ = wrap(ψ_mag − ψ̂) is the heading error of the tilt-compensated magnetometer heading plus
  the declination of the field model (:func:`flight_sim.sensors.models.dipole_field_ned_t`).
  k_p = 2/τ, k_i = 1/τ² (a critically damped second-order error response, time constant τ).
* **Altitude**: US76 pressure altitude of the barometer minus an offset estimated from the GNSS
  height (the running mean of h_baro − h_gnss for the first τ_h of fixes, then a first-order
  low-pass of time constant τ_h); vertical speed −v_d of the GNSS.
* **Air data**: Mach from q_c / p (subsonic isentropic), true airspeed V = M a(T) with the US76
  temperature at the pressure altitude; α, β from the vanes.
* **Position, velocity**: the GNSS fix (flat-Earth mapping back to NED), velocity rotated into
  FRD with the estimated attitude.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from typing import Any

import numpy as np

from flight_sim import earth, frames
from flight_sim.atmosphere import us76_scalar
from flight_sim.constants import GAMMA_AIR_ND, R_AIR_JPKGK
from flight_sim.kernels import quat_dcm_frd_from_ned_py
from flight_sim.sensors import models

#: Time constant [s] of the low-pass on the GNSS correction of the gyro-and-airspeed
#: acceleration; one fix period (0.1 s) = each fix's correction taken whole.  Measured on the
#: 747 scenario (seed 1, truth-flown, max |error| of φ/θ/ψ): 0.1 s 1.1/0.9/1.8°, 0.3 s
#: 2.3/1.7/4.2°, 1 s 6.7/4.6/12.7°: the correction must follow the unmodelled dV/dt of a pitch
#: manoeuvre (V α̇ offsets most of q V), and the attitude filter averages its noise (0.6 m/s²
#: per difference of fixes) down to a few tenths of a degree.
ACCEL_TAU_S = 0.1
#: The correction starts as the mean of the fixes so far and this many zero samples (0: the first
#: difference taken whole).
CORR_PRIOR_FIXES = 0


def _wrap(a: float) -> float:
    return math.remainder(a, 2.0 * math.pi)


class SensorFusion:
    """Estimator fed one frame at a time: call the sensor methods for the samples of a frame
    (any order; :meth:`imu` last, it integrates), then :meth:`state`.

    Parameters
    ----------
    imu_rate_hz, gnss_rate_hz : float   the IMU's and the GNSS's output rates [Hz]
    gnss_latency_s : float       the GNSS's latency [s] (the history kept for its correction)
    origin_lat_rad, origin_lon_rad : float   the simulator's ``earth.origin_*`` [rad]: fixes map
                                 to the local NED frame tangent there
    attitude_tau_s : float       τ of the attitude filter [s]
    altitude_tau_s : float       τ_h of the baro offset [s]
    """

    def __init__(
        self,
        imu_rate_hz: float,
        gnss_rate_hz: float,
        gnss_latency_s: float,
        origin_lat_rad: float,
        origin_lon_rad: float,
        attitude_tau_s: float = 5.0,
        altitude_tau_s: float = 30.0,
    ) -> None:
        self.dt_s = 1.0 / imu_rate_hz
        self.gnss_dt_s = 1.0 / gnss_rate_hz
        self.hist_len = int(round((gnss_latency_s + 2.0 * self.gnss_dt_s) / self.dt_s)) + 2
        self.origin = (origin_lat_rad, origin_lon_rad)
        self.kp = 2.0 / attitude_tau_s
        self.ki = 1.0 / attitude_tau_s**2
        self.altitude_tau_s = altitude_tau_s
        self.reset()

    def reset(self) -> None:
        self.quat: list[float] | None = None  # [w, x, y, z] FRD from NED
        self.bias = [0.0, 0.0, 0.0]
        self.omega = [0.0, 0.0, 0.0]
        self.p_static_pa = math.nan
        self.h_baro_m = math.nan
        # (t [s], pressure altitude [m]) of the recent barometer samples
        self.baro_hist: deque[tuple[float, float]] = deque(maxlen=self.hist_len)
        self.qc_pa = math.nan
        self._airspeed: float | None = None
        self.alpha_rad = 0.0
        self.beta_rad = 0.0
        self.b_frd_t: list[float] | None = None
        self.declination_rad = self._declination(*self.origin, 0.0)
        self.offset_m = 0.0
        self.offset_count = 0
        self.pos_ned_m = [0.0, 0.0, 0.0]
        self.v_ned_mps = [0.0, 0.0, 0.0]
        self.a_corr_frd_mps2 = [0.0, 0.0, 0.0]  # GNSS minus gyro-and-airspeed acceleration
        self.corr_count = 0
        # (t [s], ω × V_air in FRD [m/s²], R_E^B row-major) of the recent IMU samples
        self.a_gyro_hist: deque[tuple[float, Any, Any]] = deque(maxlen=self.hist_len)
        self.have_gnss = False

    @staticmethod
    def _declination(lat: float, lon: float, h: float) -> float:
        b = models.dipole_field_ned_t(lat, lon, h)
        return math.atan2(float(b[1]), float(b[0]))

    # ---------------------------------------------------------------------------- inputs
    def baro(self, t_s: float, p_pa: float) -> None:
        """A barometer sample of time ``t_s`` [s]."""
        self.p_static_pa = p_pa
        self.h_baro_m = models.pressure_altitude_m(p_pa)
        self.baro_hist.append((t_s, self.h_baro_m))
        self._airspeed = None

    def pitot(self, qc_pa: float) -> None:
        self.qc_pa = qc_pa
        self._airspeed = None

    def vanes(self, alpha_rad: float, beta_rad: float) -> None:
        self.alpha_rad, self.beta_rad = alpha_rad, beta_rad

    def mag(self, b_frd_t: Sequence[float]) -> None:
        self.b_frd_t = [float(c) for c in b_frd_t]

    def gnss(
        self, t_s: float, lat_rad: float, lon_rad: float, h_m: float, v_ned_mps: Sequence[float]
    ) -> None:
        """A fix measured at ``t_s`` [s] (its stamp: it arrives ``latency`` later)."""
        self.pos_ned_m = list(earth.flat_ned_from_geodetic(*self.origin, lat_rad, lon_rad, h_m))
        v = [float(c) for c in v_ned_mps]
        if self.have_gnss:
            # GNSS acceleration over (t − P, t], rotated into FRD with each IMU sample's
            # attitude, against ω × V_air over the same samples: the difference is the part
            # ω × V_air misses (a rate bias times V, dV/dt), body-fixed, so it is kept in FRD (in
            # NED a 30° turn would rotate it away: 1.8° of bank for the 747's 0.58 m/s²)
            window = [e for e in self.a_gyro_hist if t_s - self.gnss_dt_s < e[0] <= t_s + 1e-9]
            if window:
                a_gnss = [(v[i] - self.v_ned_mps[i]) / self.gnss_dt_s for i in range(3)]
                z = [0.0, 0.0, 0.0]
                for _, a_b, r in window:
                    for i in range(3):
                        a_g = (
                            r[3 * i] * a_gnss[0]
                            + r[3 * i + 1] * a_gnss[1]
                            + r[3 * i + 2] * a_gnss[2]
                        )
                        z[i] += (a_g - a_b[i]) / len(window)
                # a running mean with a prior of CORR_PRIOR_FIXES zero samples, then a low-pass
                # of ACCEL_TAU_S: one difference of fixes has 0.6 m/s² of noise
                n_lp = ACCEL_TAU_S / self.gnss_dt_s
                self.corr_count += 1
                gain = 1.0 / max(1.0, min(CORR_PRIOR_FIXES + self.corr_count, n_lp))
                for i in range(3):
                    self.a_corr_frd_mps2[i] += gain * (z[i] - self.a_corr_frd_mps2[i])
        self.v_ned_mps = v
        self.declination_rad = self._declination(lat_rad, lon_rad, h_m)
        # the baro altitude of the fix's own time (it arrives `latency` late: 0.5 m in a climb)
        h_baro = next((h for t, h in reversed(self.baro_hist) if t <= t_s + 1e-9), math.nan)
        if math.isfinite(h_baro):
            sample = h_baro - h_m
            n_avg = self.altitude_tau_s / self.gnss_dt_s  # fixes averaged before the low-pass
            if self.offset_count < n_avg:
                self.offset_count += 1
                self.offset_m += (sample - self.offset_m) / self.offset_count
            else:
                self.offset_m += (sample - self.offset_m) / n_avg
        self.have_gnss = True

    # ------------------------------------------------------------------------ air data
    def airspeed_mps(self) -> float:
        """True airspeed [m/s] of the last pitot and baro samples (NaN before both)."""
        if self._airspeed is None:
            self._airspeed = self._true_airspeed()
        return self._airspeed

    def _true_airspeed(self) -> float:
        if not (math.isfinite(self.qc_pa) and math.isfinite(self.p_static_pa)):
            return math.nan
        mach = models.mach_from_impact_pressure(self.qc_pa, self.p_static_pa)
        try:
            t_k = us76_scalar(self.h_baro_m)[0]
        except ValueError:
            return math.nan
        return mach * math.sqrt(GAMMA_AIR_ND * R_AIR_JPKGK * t_k)

    def altitude_m(self) -> float:
        return self.h_baro_m - self.offset_m

    # ------------------------------------------------------------------------ attitude
    def _kinematic_accel_frd(self, gyro):
        """ω × V_air (FRD [m/s²]) with V_air = V (cos α cos β, sin β, sin α cos β): the
        acceleration of steady flight (a coordinated turn's centripetal part), from the raw rates
        (a bias estimate inside it made the filter unstable: V ≈ 236 m/s is a loop gain)."""
        va = self.airspeed_mps()
        if not math.isfinite(va):
            va = 0.0
        ca, sa = math.cos(self.alpha_rad), math.sin(self.alpha_rad)
        cb, sb = math.cos(self.beta_rad), math.sin(self.beta_rad)
        vx, vy, vz = va * ca * cb, va * sb, va * sa * cb
        p, q, r = gyro
        return (q * vz - r * vy, r * vx - p * vz, p * vy - q * vx)

    def _gravity_dir(self, accel, a_kin_frd):
        """Measured direction of gravity (down) in FRD: normalize(a_kin − f)."""
        d = (a_kin_frd[0] - accel[0], a_kin_frd[1] - accel[1], a_kin_frd[2] - accel[2])
        n = math.sqrt(d[0] ** 2 + d[1] ** 2 + d[2] ** 2)
        return None if n < 1.0 else (d[0] / n, d[1] / n, d[2] / n)

    def _mag_heading(self, phi: float, theta: float) -> float | None:
        if self.b_frd_t is None:
            return None
        mx, my, mz = self.b_frd_t
        sp, cp, st, ct = math.sin(phi), math.cos(phi), math.sin(theta), math.cos(theta)
        xh = mx * ct + my * sp * st + mz * cp * st
        yh = my * cp - mz * sp
        if xh == 0.0 and yh == 0.0:
            return None
        return math.atan2(-yh, xh) + self.declination_rad

    def imu(
        self, t_s: float, gyro_frd_radps: Sequence[float], accel_frd_mps2: Sequence[float]
    ) -> None:
        """An IMU sample of time ``t_s`` [s]: one step of the filter."""
        gyro = [float(c) for c in gyro_frd_radps]
        accel = [float(c) for c in accel_frd_mps2]
        a_b = self._kinematic_accel_frd(gyro)
        if self.quat is None:
            # the first sample's specific force alone (exact for a start from steady straight
            # flight): a_b would carry the unknown rate bias times V (3.4° of bank for seed 1)
            d_meas = self._gravity_dir(accel, (0.0, 0.0, 0.0))
            if d_meas is None:
                return
            theta = math.asin(max(-1.0, min(1.0, -d_meas[0])))
            phi = math.atan2(d_meas[1], d_meas[2])
            psi = self._mag_heading(phi, theta) or 0.0
            self.quat = [float(c) for c in frames.quat_from_euler(phi, theta, psi)]
            self.omega = gyro
            return
        dcm = quat_dcm_frd_from_ned_py(*self.quat)
        # a_kin = ω × V_air + the GNSS correction (FRD)
        c = self.a_corr_frd_mps2
        a_kin = [a_b[i] + c[i] for i in range(3)]
        self.a_gyro_hist.append((t_s, a_b, dcm))
        d_meas = self._gravity_dir(accel, a_kin)
        # d_pred = R_E^B e_down = third column of R_E^B
        d_pred = (dcm[2], dcm[5], dcm[8])
        e = [0.0, 0.0, 0.0]
        if d_meas is not None:
            e = [
                d_meas[1] * d_pred[2] - d_meas[2] * d_pred[1],
                d_meas[2] * d_pred[0] - d_meas[0] * d_pred[2],
                d_meas[0] * d_pred[1] - d_meas[1] * d_pred[0],
            ]
        phi, theta, psi = frames.euler_from_quat(self.quat)
        psi_mag = self._mag_heading(phi, theta)
        if psi_mag is not None:
            e_psi = _wrap(psi_mag - psi)
            e = [e[i] + e_psi * d_pred[i] for i in range(3)]
        dt = self.dt_s
        self.bias = [self.bias[i] - self.ki * e[i] * dt for i in range(3)]
        om = [gyro[i] - self.bias[i] + self.kp * e[i] for i in range(3)]
        # q <- q ⊗ exp(½ ω dt) (exact for constant ω over the step)
        wn = math.sqrt(om[0] ** 2 + om[1] ** 2 + om[2] ** 2)
        half = 0.5 * wn * dt
        cos_h = math.cos(half)
        sin_k = math.sin(half) / wn if wn > 0.0 else 0.5 * dt
        dq = (cos_h, om[0] * sin_k, om[1] * sin_k, om[2] * sin_k)
        aw, ax, ay, az = self.quat
        bw, bx, by, bz = dq
        q = (
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        )  # Hamilton product q ⊗ dq (frames.quat_multiply, in floats)
        n = math.sqrt(q[0] ** 2 + q[1] ** 2 + q[2] ** 2 + q[3] ** 2)
        self.quat = [qi / n for qi in q]
        self.omega = [gyro[i] - self.bias[i] for i in range(3)]

    # ------------------------------------------------------------------------ output
    def ready(self) -> bool:
        """An attitude and an airspeed exist (the first IMU sample with air data)."""
        return self.quat is not None and math.isfinite(self.airspeed_mps())

    def state(self) -> tuple[list[float], dict[str, float]]:
        """(13 rigid-body entries in the :mod:`flight_sim.rigid_body` layout, air data
        ``{airspeed_mps, alpha_rad, beta_rad}``) of the estimate."""
        quat = self.quat or [1.0, 0.0, 0.0, 0.0]
        v_frd = frames.dcm_frd_from_ned(quat) @ np.array(self.v_ned_mps)
        xs = [
            self.pos_ned_m[0],
            self.pos_ned_m[1],
            -self.altitude_m(),
            *quat,
            *(float(c) for c in v_frd),
            *self.omega,
        ]
        air = {
            "airspeed_mps": self.airspeed_mps(),
            "alpha_rad": self.alpha_rad,
            "beta_rad": self.beta_rad,
        }
        return xs, air
