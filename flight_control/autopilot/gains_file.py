"""Gains files (``config/gains/<name>.yaml``) of the fixed-wing autopilot: :func:`load_gains`.

Errors are :class:`flight_sim.config.ConfigError` naming the file, the key and the allowed range.
"""
import math
from dataclasses import dataclass

from flight_control.autopilot.gains import (PITCH_VARIANTS, AirspeedHoldGains, AltitudeHoldGains, HeadingHoldGains,
                                            PitchHoldGains, PitchSASGains, RollGains, YawDamperGains, check_number)


@dataclass(frozen=True)
class AutopilotGains:
    """All loop gains of one vehicle (one ``config/gains/<name>.yaml``); ``None`` = loop not designed."""

    vehicle: str
    rate_hz: float
    pitch_hold: PitchHoldGains
    pitch_sas: PitchSASGains
    altitude_hold: AltitudeHoldGains
    yaw_damper: YawDamperGains = None
    roll: RollGains = None
    heading_hold: HeadingHoldGains = None
    airspeed_hold: AirspeedHoldGains = None

    def __post_init__(self):
        check_number("AutopilotGains", "rate_hz", self.rate_hz, 1.0, 1000.0)

    @property
    def dt_s(self):
        return 1.0 / self.rate_hz


def _read(reader, cls, spec):
    """Build ``cls`` from a section: ``spec`` maps field → ('num'|'angle'|'angle_rate'|'str', lo, hi)."""
    kwargs = {}
    for name, (kind, lo, hi) in spec.items():
        if kind == "str":
            if reader.has(name):
                kwargs[name] = reader.string(name, choices=lo)
        elif kind == "num":
            if reader.has(name):
                kwargs[name] = reader.number(name, min=lo, max=hi)
        else:  # angles: field "<base>_rad" or "<base>_radps" read from <base>_deg / <base>_degps
            base = name[: -len("_radps")] if name.endswith("_radps") else name[: -len("_rad")]
            if kind == "angle":
                if reader.has(base + "_deg") or reader.has(base + "_rad"):
                    kwargs[name] = reader.angle(base, min_deg=lo, max_deg=hi)
            else:
                if reader.has(base + "_degps"):
                    kwargs[name] = math.radians(reader.number(base + "_degps", min=lo, max=hi, min_exclusive=True))
                elif reader.has(base + "_radps"):
                    kwargs[name] = reader.number(base + "_radps", min=math.radians(lo), min_exclusive=True)
    reader.finish()
    try:
        return cls(**kwargs)
    except ValueError as exc:
        raise reader.error(None, str(exc)) from None


_SPECS = {
    "pitch_hold": (PitchHoldGains, {"k": ("num", -100.0, 100.0), "variant": ("str", PITCH_VARIANTS, None),
                                    "integral_per_s": ("num", 0.0, 100.0), "derivative_s": ("num", 0.0, 100.0),
                                    "derivative_filter_s": ("num", 0.0, 10.0),
                                    "elevator_limit_rad": ("angle", 0.1, 60.0),
                                    "elevator_rate_radps": ("angle_rate", 0.0, 1000.0)}),
    "pitch_sas": (PitchSASGains, {"k_theta": ("num", -100.0, 100.0), "k_q": ("num", -100.0, 100.0),
                                  "elevator_limit_rad": ("angle", 0.1, 60.0)}),
    "yaw_damper": (YawDamperGains, {"k_r": ("num", -100.0, 100.0), "washout_omega0_radps": ("num", 0.0, 10.0),
                                    "k_beta": ("num", 0.0, 100.0),
                                    "rudder_limit_rad": ("angle", 0.1, 60.0),
                                    "rudder_rate_radps": ("angle_rate", 0.0, 1000.0)}),
    "roll": (RollGains, {"k_p": ("num", -100.0, 100.0), "k_phi": ("num", 0.0, 100.0),
                         "ki_phi_per_s2": ("num", 0.0, 100.0),
                         "p_ref_limit_radps": ("angle_rate", 0.0, 360.0),
                         "phi_ref_limit_rad": ("angle", 1.0, 80.0), "aileron_limit_rad": ("angle", 0.1, 60.0),
                         "aileron_rate_radps": ("angle_rate", 0.0, 1000.0)}),
    "altitude_hold": (AltitudeHoldGains, {"k_h_radpm": ("num", 0.0, 1.0), "ki_h_radpm_s": ("num", 0.0, 1.0),
                                          "k_hdot_radpmps": ("num", 0.0, 1.0),
                                          "theta_ref_min_rad": ("angle", -45.0, 45.0),
                                          "theta_ref_max_rad": ("angle", -45.0, 45.0)}),
    "heading_hold": (HeadingHoldGains, {"k_psi": ("num", 0.0, 100.0), "ki_psi_per_s": ("num", 0.0, 10.0),
                                        "phi_ref_limit_rad": ("angle", 1.0, 80.0)}),
    "airspeed_hold": (AirspeedHoldGains, {"k_v_per_mps": ("num", 0.0, 10.0), "ki_v_per_m": ("num", 0.0, 10.0)}),
}


def load_gains(name_or_path):
    """Load ``config/gains/<name>.yaml`` (or a path) into :class:`AutopilotGains`.

    Errors are :class:`flight_sim.config.ConfigError` naming the file, the key and the allowed range.
    """
    from flight_sim.config import ConfigReader, resolve

    path = resolve(name_or_path, "gains")
    reader = ConfigReader.from_file(path)
    kwargs = {"vehicle": reader.string("vehicle"), "rate_hz": reader.number("rate_hz", min=1.0, max=1000.0)}
    reader.raw("source", None)   # free-text provenance
    for section, (cls, spec) in _SPECS.items():
        if reader.has(section):
            kwargs[section] = _read(reader.section(section), cls, spec)
        elif section in ("pitch_hold", "pitch_sas", "altitude_hold"):
            raise reader.error(section, "missing required section")
    reader.finish()
    return AutopilotGains(**kwargs)
