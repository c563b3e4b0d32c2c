"""Vehicle-file loader of the quadrotor plant (YAML ``type: quadrotor``, see docs/quadrotor.md):
:func:`load` builds a :class:`flight_sim.quadrotor.QuadrotorPlant`, :func:`load_params` gives the
:class:`flight_sim.quadrotor_params.QuadrotorParams` of a file."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from flight_sim import vehicle_declarations as vd
from flight_sim.config import ConfigError, ConfigReader, resolve
from flight_sim.constants import G0_MPS2
from flight_sim.quadrotor import QuadrotorPlant
from flight_sim.quadrotor_params import (
    MIXER_MAX_COND,
    N_ROTORS,
    X_SPIN,
    QuadrotorParams,
    mixer_matrix,
    x_layout,
)


def load(reader: ConfigReader) -> QuadrotorPlant:
    """Build a :class:`QuadrotorPlant` from a vehicle file (``type: quadrotor``); see
    docs/quadrotor.md.

    Every key is range-checked (ranges declared in
    :mod:`flight_sim.vehicle_declarations`) and unknown keys are refused; a failure raises one
    :class:`flight_sim.config.ConfigError` naming the file and the key.

    Keys: ``name``, ``mass_kg``, ``inertia_kgm2: {ixx, iyy, izz}``, ``arm_m``, ``k_f``
    [N/(rad/s)²], ``k_m_m`` [m], ``motor_time_constant_s``, ``omega_min_radps``,
    ``omega_max_radps``, optional ``drag_nu_kgpm``, ``drag_mu_kgm2``, ``spin`` (list of 4 ±1) and
    ``rotor_xy_frd_m`` (list of 4 [x, y] pairs, default the X layout), optional ``description``,
    ``sources`` (free text, not interpreted).
    """
    name = reader.string("name")
    reader.raw("description", None)
    reader.raw("sources", None)
    q = vd.read_group(vd.QUADROTOR, reader)
    mass = q["mass_kg"]
    inertia_reader = reader.section("inertia_kgm2")
    inertia = tuple(vd.read_group(vd.QUADROTOR_INERTIA, inertia_reader).values())
    inertia_reader.finish()
    ixx, iyy, izz = inertia
    if ixx + iyy < izz or iyy + izz < ixx or izz + ixx < iyy:
        raise reader.error(
            "inertia_kgm2",
            f"({ixx:g}, {iyy:g}, {izz:g}) violates the triangle inequality "
            "I_x + I_y >= I_z (and cyclic) of a real body",
        )
    arm, k_f, k_m, tau = q["arm_m"], q["k_f"], q["k_m_m"], q["motor_time_constant_s"]
    wmin, wmax = q["omega_min_radps"], q["omega_max_radps"]
    if wmax <= wmin:
        raise reader.error("omega_max_radps", f"{wmax!r} must exceed omega_min_radps {wmin!r}")
    nu, mu = q["drag_nu_kgpm"], q["drag_mu_kgm2"]
    spin: tuple[float, ...] = X_SPIN
    if reader.has("spin"):
        raw = reader.vector("spin", N_ROTORS)
        if any(s not in (-1.0, 1.0) for s in raw):
            raise reader.error(
                "spin", f"entries must be +1 (CW seen from above) or -1 (CCW), got {raw!r}"
            )
        spin = tuple(int(s) for s in raw)
    xy: tuple[tuple[float, float], ...] | None = None
    if reader.has("rotor_xy_frd_m"):
        raw = reader.raw("rotor_xy_frd_m")
        if not isinstance(raw, list) or len(raw) != N_ROTORS:
            raise reader.error(
                "rotor_xy_frd_m", f"must be a list of {N_ROTORS} [x, y] pairs [m], got {raw!r}"
            )
        sub = {f"rotor_{i}": v for i, v in enumerate(raw)}
        rr = type(reader)(sub, reader.file, reader.key("rotor_xy_frd_m"))
        pairs = [rr.vector(f"rotor_{i}", 2) for i in range(N_ROTORS)]
        xy = tuple((p[0], p[1]) for p in pairs)
    reader.finish()
    # Physical consistency checks that span several keys, each reported on the key that fixes it.
    mixer = mixer_matrix(xy if xy is not None else x_layout(arm), spin, k_m)
    cond = np.linalg.cond(mixer)
    if not np.isfinite(cond) or cond > MIXER_MAX_COND:
        key = "spin" if reader.has("spin") else ("rotor_xy_frd_m" if xy is not None else "arm_m")
        raise reader.error(
            key,
            f"mixer is not invertible (condition number {cond:.3g}): the rotors cannot "
            "produce independent Z_c, L_c, M_c, N_c",
        )
    hover_omega = math.sqrt(mass * G0_MPS2 / (N_ROTORS * k_f))
    if hover_omega >= wmax:
        raise reader.error(
            "omega_max_radps",
            f"{wmax!r} is below the hover rotor speed {hover_omega:.1f} rad/s "
            "(m g / (4 k_f)): the vehicle cannot hover",
        )
    try:
        params = QuadrotorParams(
            name=name,
            mass_kg=mass,
            inertia_diag_kgm2=inertia,
            arm_m=arm,
            k_f=k_f,
            k_m_m=k_m,
            motor_time_constant_s=tau,
            omega_min_radps=wmin,
            omega_max_radps=wmax,
            drag_nu_kgpm=nu,
            drag_mu_kgm2=mu,
            rotor_xy_frd_m=xy,
            spin=spin,
        )
    except ValueError as exc:  # every case is caught above; keep the file name on anything left
        raise ConfigError(reader.file, None, str(exc)) from None
    return QuadrotorPlant(params)


def load_params(name_or_path: str | Path) -> QuadrotorParams:
    """:class:`QuadrotorParams` of a quadrotor vehicle file (stem under config/vehicles or a
    path)."""
    reader = ConfigReader.from_file(resolve(name_or_path, "vehicles"))
    if reader.string("type", choices=("fixed_wing", "quadrotor")) != "quadrotor":
        raise ConfigError(name_or_path, "type", "is not a quadrotor vehicle file")
    return load(reader).params
