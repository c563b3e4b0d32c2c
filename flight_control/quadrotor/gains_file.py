"""Quadrotor gains files (``config/gains/quad_*.yaml``): :func:`load_gains` and
:func:`controller_from_files`.

Errors are :class:`flight_sim.config.ConfigError` naming the file and key.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

from flight_control.quadrotor.controller import LIMITS, ControlLimits, QuadrotorController
from flight_control.quadrotor.design import (
    LOOP,
    METHODS,
    POLE_PLACEMENT,
    BrysonWeights,
    LoopSpec,
    LqrSpec,
    PolePlacementSpec,
    design,
)
from flight_sim.config import ConfigError, ConfigReader, resolve
from flight_sim.settings import Setting, SettingGroup

if TYPE_CHECKING:
    from flight_control.quadrotor.design import DesignReport
    from flight_sim.quadrotor import QuadrotorPlant


def _flat(loop: str, doc: str) -> tuple[Setting, ...]:
    return tuple(replace(s, name=f"{loop}_{s.name}", doc=f"{s.doc} of the {doc}") for s in LOOP)


#: The pole-placement spec and limits as one flat group: the quad_controller node's ``tuning.*``
#: parameters (:class:`flight_control.nodes.quad_controller_node.QuadTuning`), made from the same
#: declarations.
TUNING = SettingGroup(
    "quadrotor tuning",
    "The quad_controller node's live `tuning.*` parameters (pole placement and limits, SI units).",
    (
        *_flat("attitude", "roll and pitch loops"),
        *POLE_PLACEMENT,
        *_flat("altitude", "altitude loop"),
        *_flat("yaw", "yaw loop"),
        *LIMITS,
    ),
    param_prefix="tuning.",
)


@dataclass(frozen=True)
class GainsFile:
    """Everything a gains file defines: the selected method, both specs, the limits, the vehicle it
    is for."""

    method: str
    pole_placement: PolePlacementSpec
    lqr: LqrSpec
    limits: ControlLimits
    vehicle: str | None = None
    file: str | None = None

    def spec(self, method: str | None = None) -> PolePlacementSpec | LqrSpec:
        """The spec of ``method`` (default: the file's)."""
        return self.pole_placement if (method or self.method) == "pole_placement" else self.lqr


def _loop(reader: ConfigReader, name: str) -> LoopSpec:
    sec = reader.section(name)
    spec = LoopSpec(**{s.name: s.read(sec) for s in LOOP})
    sec.finish()
    return spec


def _bryson(reader: ConfigReader, name: str, n: int) -> BrysonWeights:
    sec = reader.section(name)
    xs = sec.vector("max_state", n)
    for i, v in enumerate(xs):
        if v <= 0.0:
            raise sec.error(f"max_state[{i}]", f"{v!r} out of range (allowed: (0, inf))")
    umax = sec.number("max_input", min=0.0, min_exclusive=True)
    sec.finish()
    return BrysonWeights(tuple(xs), umax)


def load_gains(name_or_path: str | os.PathLike[str]) -> GainsFile:
    """Read and validate a quadrotor gains file (stem under config/gains or a path):
    :class:`GainsFile`.

    Errors are :class:`flight_sim.config.ConfigError` naming the file and key.
    """
    path = resolve(name_or_path, "gains")
    reader = ConfigReader.from_file(path)
    reader.raw("description", None)
    vehicle = reader.string("vehicle", None) if reader.has("vehicle") else None
    method = reader.string("method", choices=METHODS)
    pp = reader.section("pole_placement")
    pp_spec = PolePlacementSpec(
        attitude=_loop(pp, "attitude"),
        altitude=_loop(pp, "altitude"),
        yaw=_loop(pp, "yaw"),
        **{s.name: s.read(pp) for s in POLE_PLACEMENT},
    )
    pp.finish()
    lq = reader.section("lqr")
    lqr_spec = LqrSpec(
        _bryson(lq, "longitudinal", 4),
        _bryson(lq, "lateral", 4),
        _bryson(lq, "vertical", 2),
        _bryson(lq, "spin", 2),
    )
    lq.finish()
    lim = reader.section("limits")
    limits = ControlLimits(**{s.name: s.read(lim) for s in LIMITS})
    lim.finish()
    reader.finish()
    return GainsFile(method, pp_spec, lqr_spec, limits, vehicle, str(path))


def controller_from_files(
    vehicle: str | os.PathLike[str],
    gains_file: str | os.PathLike[str] | None = None,
    method: str | None = None,
) -> tuple[QuadrotorPlant, QuadrotorController, DesignReport]:
    """Convenience: plant, controller and design report from a vehicle and gains file.

    ``gains_file`` defaults to ``quad_<vehicle name>``; ``method`` overrides the file's choice.
    Returns ``(plant, controller, report)``.
    """
    from flight_sim.quadrotor import QuadrotorPlant
    from flight_sim.vehicle import load_vehicle

    plant = load_vehicle(os.fspath(vehicle))
    if not isinstance(plant, QuadrotorPlant):
        raise ConfigError(vehicle, "type", "is not a quadrotor vehicle file")
    gf = load_gains(gains_file or f"quad_{plant.params.name}")
    if gf.vehicle is not None and gf.vehicle != plant.params.name:
        raise ConfigError(
            gf.file or os.fspath(gains_file or f"quad_{plant.params.name}"),
            "vehicle",
            f"gains are for {gf.vehicle!r}, not for vehicle {plant.params.name!r}",
        )
    chosen = method or gf.method
    if chosen not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {chosen!r}")
    report = design(plant, chosen, gf.spec(chosen))
    return plant, QuadrotorController(plant.params, report.gains, gf.limits), report


#: The quad_controller node's own parameters besides :data:`flight_control.settings.CONTROLLER`
#: (its gains are :data:`TUNING`); the methods are the designer's (:data:`METHODS`).
QUAD_CONTROLLER = SettingGroup(
    "quad_controller node",
    "Parameters of the quadrotor controller node besides those of every controller node.",
    (
        Setting(
            "vehicle",
            "-",
            "quadrotor vehicle file stem under config/vehicles or a path",
            "x500",
            kind="str",
            read_only=True,
        ),
        Setting(
            "method",
            "-",
            "gain design: " + " | ".join(METHODS) + " (not given: the gains file's choice)",
            None,
            kind="str",
            choices=METHODS,
            read_only=True,
            unset="",
        ),
    ),
)
