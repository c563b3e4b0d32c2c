"""A vehicle's sensor suite: the ``sensors`` section of its vehicle file (one sub-section per
sensor, read through the declarations of :mod:`flight_sim.sensors.declarations`), the publication
schedule, and one frame's measurements from the truth.

Schedule (integer ns, the simulator's stamps): sensor s with period P_s and latency L_s takes
sample n at t_n = n P_s and publishes it at t_n + L_s, stamped t_n (REP-145: the stamp is the
time of measurement).  P_s and L_s must be whole multiples of the simulator's frame, so a sample
falls on a frame and every node can tell from a frame's stamp alone which samples that frame
carries (:meth:`SensorSuite.due`): what lets a controller wait for exactly those messages and
keeps lockstep deterministic (docs/sensors.md).
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Collection
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from flight_sim import config, earth, frames
from flight_sim.atmosphere import us76_scalar
from flight_sim.config import ConfigError, ConfigReader
from flight_sim.sensors import models
from flight_sim.sensors.declarations import PART_GROUPS, RUN
from flight_sim.simtime import NS_PER_S

SENSOR_NAMES = tuple(PART_GROUPS)
#: sensor -> its model class (every implementation of
#: :class:`flight_sim.sensors.models.SensorModel`)
MODELS: dict[str, type[models.SensorModel]] = {
    "imu": models.ImuModel,
    "gnss": models.GnssModel,
    "baro": models.BaroModel,
    "pitot": models.PitotModel,
    "mag": models.MagModel,
    "vanes": models.VanesModel,
}


@dataclass(frozen=True)
class SuiteSpec:
    """The validated ``sensors`` section: ``{sensor: {setting: SI value}}`` for the sensors the
    vehicle has, and the file it came from."""

    parts: dict[str, dict[str, Any]]
    source: str

    def __post_init__(self) -> None:
        # (sensor, period [ns], latency [ns]) once: due() runs every frame
        sched = tuple((n, self.period_ns(n), self.latency_ns(n)) for n in self.parts)
        object.__setattr__(self, "_schedule", sched)

    def period_ns(self, name: str) -> int:
        return int(round(NS_PER_S / self.parts[name]["rate_hz"]))

    def latency_ns(self, name: str) -> int:
        return int(round(NS_PER_S * self.parts[name].get("latency_s", 0.0)))

    def check_frame(self, frame_ns: int) -> None:
        """ValueError naming the sensor unless every period and latency is a multiple of
        ``frame_ns``."""
        for name in self.parts:
            for what, v in (
                ("rate_hz", self.period_ns(name)),
                ("latency_s", self.latency_ns(name)),
            ):
                if v % frame_ns:
                    raise ValueError(
                        f"{self.source}: sensors.{name}.{what}: its period/latency "
                        f"{v * 1e-9:g} s is not a multiple of the simulator's frame "
                        f"{frame_ns * 1e-9:g} s"
                    )

    def due(self, t_ns: int) -> tuple[tuple[str, int], ...]:
        """The (sensor, sample index) pairs published at frame ``t_ns``."""
        out = []
        for name, p, lat in self._schedule:  # type: ignore[attr-defined]
            k = t_ns - lat
            if k >= 0 and k % p == 0:
                out.append((name, k // p))
        return tuple(out)


def read_sensors_section(reader: ConfigReader | None, source: str) -> SuiteSpec | None:
    """The :class:`SuiteSpec` of a ``sensors`` section (None: the vehicle has no sensors);
    unknown sensors and keys are refused with file and key
    (:class:`flight_sim.config.ConfigError`)."""
    if reader is None:
        return None
    parts = {}
    for name, group in PART_GROUPS.items():
        sec = reader.section(name, None)
        if sec is None:
            continue
        values = {s.name: s.default for s in group}
        values.update(group.read(sec))
        sec.finish()
        parts[name] = values
    reader.finish()
    return SuiteSpec(parts, source)


def load_suite_spec(vehicle: str) -> SuiteSpec | None:
    """The sensors of vehicle file ``vehicle`` (stem under config/vehicles or a path)."""
    path = config.resolve(vehicle, "vehicles")
    r = ConfigReader.from_file(path)
    return read_sensors_section(r.section("sensors", None), str(path))


@dataclass(frozen=True)
class Truth:
    """What the sensors see at one instant (SI; NED/FRD; flat-Earth state or a round-Earth
    plant's geodetic position)."""

    x: npt.NDArray[np.float64]  # the 13 rigid-body states (flight_sim.rigid_body)
    specific_force_frd_mps2: npt.NDArray[np.float64] | None  # None: not computed (no IMU due)
    lat_rad: float
    lon_rad: float
    h_m: float
    airspeed_mps: float
    alpha_rad: float
    beta_rad: float
    mach: float


def truth_from_state(x: Any, f_frd: Any, out: Any, geodetic: tuple[float, float, float]) -> Truth:
    """:class:`Truth` of a state ``x`` (its first 13 entries: the flat layout, or a round-Earth
    plant's local-NED view), its specific force and :class:`flight_sim.outputs.FlightOutputs`
    ``out`` (``f_frd`` None: no IMU sample wanted); ``geodetic`` = (lat [rad], lon [rad], h [m])
    of ``x``: the simulation's truth (:attr:`flight_sim.sim_builder.BuiltSimulation.geodetic`,
    what ``truth/navsat`` publishes), so that the GNSS is right over a round Earth too."""
    lat, lon, h = geodetic
    return Truth(
        np.asarray(x[:13], dtype=float),
        None if f_frd is None else np.asarray(f_frd, dtype=float),
        float(lat),
        float(lon),
        float(h),
        out.airspeed_mps,
        out.alpha_rad,
        out.beta_rad,
        out.mach,
    )


def truth_from_flat_state(
    x: Any, f_frd: Any, out: Any, origin_lat_rad: float, origin_lon_rad: float
) -> Truth:
    """:func:`truth_from_state` of a flat-Earth state whose origin is (``origin_lat_rad``,
    ``origin_lon_rad``) (geodetic position by
    :func:`flight_sim.earth.geodetic_from_flat_ned`, the flat simulation's mapping)."""
    geo = earth.geodetic_from_flat_ned(origin_lat_rad, origin_lon_rad, x[0:3])
    return truth_from_state(x, f_frd, out, geo)


def static_pressure_pa(h_m: float) -> float:
    """US76 static pressure [Pa] at geometric altitude h [m] (NaN outside −5..86 km)."""
    try:
        return us76_scalar(h_m)[1]
    except ValueError:
        return math.nan


class SensorSuite:
    """The models of a :class:`SuiteSpec`, seeded; :meth:`measure` gives one frame's readings.

    ``measure(t_ns, truth, wanted)`` returns ``{sensor: (stamp_ns, reading)}`` for the sensors
    due at ``t_ns`` whose names are in ``wanted`` (the topics with a subscriber; the others are
    not computed, which changes no draw: :mod:`flight_sim.sensors.draws`).  Readings: ``imu``
    (gyro_frd [rad/s], accel_frd [m/s²]); ``gnss`` (lat [rad], lon [rad], h [m], v_ned [m/s]);
    ``baro`` p [Pa]; ``pitot`` q_c [Pa]; ``mag`` B_frd [T]; ``vanes`` (α, β) [rad].  The GNSS
    sees the truth of its measurement time (kept for ``latency_s``).
    """

    def __init__(self, spec: SuiteSpec, seed: int):
        RUN["seed"].check(seed)
        self.spec = spec
        self.seed = seed
        self.models: dict[str, models.SensorModel] = {
            name: MODELS[name](p, seed) for name, p in spec.parts.items()
        }
        lat_frames = spec.latency_ns("gnss") if "gnss" in spec.parts else 0
        self._gnss_truth: deque = deque(
            maxlen=64 + lat_frames // max(1, spec.period_ns("gnss")) if "gnss" in spec.parts else 1
        )
        self._last_t_ns = -1

    def note_truth(self, t_ns: int, truth: Truth) -> None:
        """Keep the GNSS's truth at its sample times (called every frame, subscribed or not, so
        a delayed fix never lacks its truth)."""
        if t_ns < self._last_t_ns:
            self._gnss_truth.clear()  # reset: time went back
        self._last_t_ns = t_ns
        if "gnss" in self.spec.parts and t_ns % self.spec.period_ns("gnss") == 0:
            v_ned = frames.dcm_ned_from_frd(truth.x[3:7]) @ truth.x[7:10]
            self._gnss_truth.append((t_ns, truth.lat_rad, truth.lon_rad, truth.h_m, v_ned))

    def measure(
        self, t_ns: int, truth: Truth, wanted: Collection[str] = SENSOR_NAMES
    ) -> dict[str, tuple[int, Any]]:
        self.note_truth(t_ns, truth)
        out: dict[str, tuple[int, Any]] = {}
        for name, n in self.spec.due(t_ns):
            if name not in wanted:
                continue
            m = self.models[name]
            stamp = n * self.spec.period_ns(name)
            if name == "imu":
                if truth.specific_force_frd_mps2 is None:
                    continue
                out[name] = (stamp, m.measure(n, truth.x[10:13], truth.specific_force_frd_mps2))
            elif name == "gnss":
                past = next((e for e in self._gnss_truth if e[0] == stamp), None)
                if past is None:  # its truth is older than the buffer (cannot happen in a run)
                    continue
                out[name] = (stamp, m.measure(n, *past[1:]))
            elif name == "baro":
                out[name] = (stamp, m.measure(n, static_pressure_pa(truth.h_m)))
            elif name == "pitot":
                qc = models.impact_pressure_pa(static_pressure_pa(truth.h_m), truth.mach)
                out[name] = (stamp, m.measure(n, qc if math.isfinite(qc) else 0.0))
            elif name == "mag":
                b_ned = models.dipole_field_ned_t(truth.lat_rad, truth.lon_rad, truth.h_m)
                out[name] = (stamp, m.measure(n, models.body_field_t(truth.x[3:7], b_ned)))
            elif name == "vanes":
                out[name] = (stamp, m.measure(n, truth.alpha_rad, truth.beta_rad))
        return out


__all__ = [
    "MODELS",
    "ConfigError",
    "SENSOR_NAMES",
    "SensorSuite",
    "SuiteSpec",
    "Truth",
    "load_suite_spec",
    "read_sensors_section",
    "static_pressure_pa",
    "truth_from_flat_state",
    "truth_from_state",
]
