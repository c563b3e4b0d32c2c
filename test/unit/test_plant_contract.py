"""The plant contract (flight_sim.plant.Plant): every plant class of the plant core, discovered,
against the protocol and the same physical invariants.

Discovery: every module of ``flight_sim`` outside its ROS adapters (``flight_sim.nodes``) is
imported and every class defined there with ``rhs`` and ``STATE_NAMES`` is a plant; a new plant is
picked up without editing this file.  Instances: every shipped vehicle file
(config/vehicles/*.yaml, through ``flight_sim.vehicle.load_vehicle``) plus the classmethod
``examples()`` of a plant that has no vehicle file type; a plant class with neither fails.

References of the invariants: the rigid-body equations of flight_sim.rigid_body (seed 001; Stevens,
Lewis & Johnson, "Aircraft Control and Simulation", 3rd ed., eqs. 1.7-18 and 1.7-21): in free fall
the NED acceleration is (0, 0, g) exactly, and a torque-free rigid body keeps its rotational energy
½ ωᵀJω and the magnitude of its angular momentum |Jω|; the translational energy per unit mass ½|v|²
− g z_ned is conserved under gravity alone.  Tolerances: RK4 with dt = 0.01 s over 2 s has a global
error of order dt⁴ · (rate)⁵ ~ 1e-9 relative here; the compiled step and an RK4 of ``rhs`` are the
same algorithm, so they agree to round-off (1e-12 relative, 1e-9 absolute on positions of km).
"""

import importlib
import inspect
import math
import pkgutil

import numpy as np
import pytest

import flight_sim
from flight_sim import frames, rigid_body
from flight_sim.config import config_dir
from flight_sim.initial_condition import InitialCondition
from flight_sim.integrate import RK4
from flight_sim.limits import ChannelLimits
from flight_sim.outputs import FlightOutputs
from flight_sim.plant import Plant
from flight_sim.vehicle import load_vehicle

#: Packages of flight_sim that are ROS adapters, not plant core.
ADAPTER_PREFIXES = ("flight_sim.nodes",)


def _plant_core_modules():
    out = []
    for info in pkgutil.walk_packages(flight_sim.__path__, "flight_sim."):
        if info.name.startswith(ADAPTER_PREFIXES):
            continue
        out.append(importlib.import_module(info.name))
    return out


def discover_plant_classes():
    """Every class of the plant core that has ``rhs`` and ``STATE_NAMES`` (the protocol itself
    excluded)."""
    found = {}
    for module in _plant_core_modules():
        for _, cls in inspect.getmembers(module, inspect.isclass):
            if cls.__module__ != module.__name__ or cls is Plant:
                continue
            if callable(getattr(cls, "rhs", None)) and hasattr(cls, "STATE_NAMES"):
                found[f"{cls.__module__}.{cls.__qualname__}"] = cls
    return found


def _shipped_vehicles():
    return sorted(p.stem for p in (config_dir() / "vehicles").glob("*.yaml"))


def _instances():
    """(id, plant) of every shipped vehicle file and every ``examples()`` instance."""
    out = [(name, load_vehicle(name)) for name in _shipped_vehicles()]
    for cls in discover_plant_classes().values():
        examples = getattr(cls, "examples", None)
        if examples is not None:
            out += [(f"{cls.__name__}[{i}]", p) for i, p in enumerate(examples())]
    return out


PLANT_CLASSES = discover_plant_classes()
INSTANCES = _instances()
IDS = [name for name, _ in INSTANCES]
PLANTS = [plant for _, plant in INSTANCES]

#: The protocol's methods and their positional parameters after ``self``.
PROTOCOL_METHODS = {
    "rhs": ("t", "x", "u", "out"),
    "step": ("t", "x", "u", "dt"),
    "post_step": ("x",),
    "wind_ned_mps": ("t",),
    "set_wind_ned_mps": ("wind",),
    "atmosphere": ("altitude_m",),
    "flight_outputs": ("t", "x"),
    "specific_force_frd_mps2": ("t", "x", "u"),
    "check_validity": ("x",),
    "channel_limits": ("neutral",),
    "initial_state_and_inputs": ("ic",),
    "free_body": (),
}


def test_discovery_finds_the_known_plants_and_covers_every_class():
    names = set(PLANT_CLASSES)
    # the three plants of the tree today; a new one is added to the discovered set, not to this
    # list
    assert {
        "flight_sim.plant.ConstantForcePlant",
        "flight_sim.fixed_wing.FixedWingPlant",
        "flight_sim.quadrotor.QuadrotorPlant",
    } <= names
    covered = {f"{type(p).__module__}.{type(p).__qualname__}" for p in PLANTS}
    missing = names - covered
    assert not missing, (
        f"plant classes without an instance to check: {sorted(missing)}; ship a vehicle file "
        "of their type or give them a classmethod examples()"
    )
    assert covered <= names, (
        f"vehicle files build classes discovery missed: {sorted(covered - names)}"
    )


@pytest.mark.parametrize("cls", list(PLANT_CLASSES.values()), ids=list(PLANT_CLASSES))
def test_class_has_the_protocol_members_with_their_signatures(cls):
    for name in ("STATE_NAMES", "STATE_UNITS", "INPUT_NAMES", "INPUT_UNITS", "N_STATES"):
        assert hasattr(cls, name), f"{cls.__name__} lacks {name}"
    for name, params in PROTOCOL_METHODS.items():
        fn = getattr(cls, name, None)
        assert callable(fn), f"{cls.__name__}.{name} missing"
        sig = inspect.signature(fn)
        positional = [
            p
            for p in list(sig.parameters.values())[1:]
            if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)
        ]
        assert len(positional) == len(params), (
            f"{cls.__name__}.{name}{sig}: expected ({', '.join(params)})"
        )
    assert isinstance(getattr(cls, "g_mps2", None), property), (
        f"{cls.__name__}.g_mps2 must be a property"
    )


@pytest.mark.parametrize("plant", PLANTS, ids=IDS)
def test_layout_names_and_limits_are_consistent(plant):
    assert isinstance(plant, Plant)
    n, m = plant.N_STATES, len(plant.INPUT_NAMES)
    for names in (plant.STATE_NAMES, plant.STATE_UNITS, plant.INPUT_NAMES, plant.INPUT_UNITS):
        assert isinstance(names, tuple) and all(isinstance(s, str) and s for s in names)
    assert len(plant.STATE_NAMES) == len(plant.STATE_UNITS) == n
    assert len(plant.INPUT_UNITS) == m
    assert len(set(plant.STATE_NAMES)) == n and len(set(plant.INPUT_NAMES)) == m
    assert plant.STATE_NAMES[: rigid_body.N_STATES] == rigid_body.STATE_NAMES
    assert plant.STATE_UNITS[: rigid_body.N_STATES] == rigid_body.STATE_UNITS
    assert isinstance(plant.mass_props, rigid_body.MassProperties)
    assert math.isfinite(plant.g_mps2) and plant.g_mps2 >= 0.0
    neutral = np.linspace(0.1, 0.2, m)
    limits = plant.channel_limits(neutral)
    # the one limits type of the project
    assert isinstance(limits, tuple) and all(type(c) is ChannelLimits for c in limits)
    assert tuple(c.name for c in limits) == plant.INPUT_NAMES
    assert [c.neutral for c in limits] == pytest.approx(neutral, abs=0.0)
    assert all(c.min_value < c.max_value for c in limits)


@pytest.mark.parametrize("plant", PLANTS, ids=IDS)
def test_initial_condition_outputs_and_validity_are_finite(plant):
    x0, u0 = plant.initial_state_and_inputs(InitialCondition())
    assert x0.shape == (plant.N_STATES,) and np.all(np.isfinite(x0))
    assert u0.shape == (len(plant.INPUT_NAMES),) and np.all(np.isfinite(u0))
    assert abs(np.linalg.norm(x0[rigid_body.QUAT]) - 1.0) < 1e-12
    for c, v in zip(plant.channel_limits(u0), u0, strict=True):
        assert c.min_value <= v <= c.max_value, c
    status = plant.check_validity(x0)
    assert status.ok and tuple(status.reasons) == (), status.reasons
    out = plant.flight_outputs(0.0, x0)
    assert isinstance(out, FlightOutputs)
    rho, a, p = plant.atmosphere(out.altitude_m)
    for name, value in vars(out).items():
        if name in ("mach", "qbar_pa") and not (math.isfinite(rho) and math.isfinite(a)):
            continue  # no atmosphere model (vacuum): NaN by definition
        assert math.isfinite(value), f"{name} = {value}"
    assert out.altitude_m == pytest.approx(-x0[2], abs=0.0)
    f = plant.specific_force_frd_mps2(0.0, x0, u0)
    assert f.shape == (3,) and np.all(np.isfinite(f))
    w = plant.wind_ned_mps(0.0)
    assert w.shape == (3,) and np.all(w == 0.0)  # shipped vehicles fly in calm air by default
    # the state round-trips through the "state" initial condition
    x1, u1 = plant.initial_state_and_inputs(InitialCondition(kind="state", state=tuple(x0)))
    np.testing.assert_allclose(x1, x0, rtol=1e-15, atol=1e-15)
    assert u1.shape == u0.shape


def _perturbed(plant):
    x0, u0 = plant.initial_state_and_inputs(InitialCondition())
    x = x0.copy()
    x[rigid_body.OMEGA_FRD] += (0.02, -0.01, 0.015)
    return x, u0


@pytest.mark.parametrize("plant", PLANTS, ids=IDS)
def test_compiled_step_is_rk4_of_rhs_and_the_quaternion_stays_unit(plant):
    xa, u = _perturbed(plant)
    xb = xa.copy()
    ref = RK4(plant.rhs, plant.N_STATES, plant.post_step)
    dt = 0.01
    for k in range(100):
        assert plant.step(k * dt, xa, u, dt) is xa
        ref.step(k * dt, xb, u, dt)
        assert abs(np.linalg.norm(xa[rigid_body.QUAT]) - 1.0) < 1e-14
    assert np.all(np.isfinite(xa))
    np.testing.assert_allclose(xa, xb, rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("plant", PLANTS, ids=IDS)
def test_free_body_has_gravity_along_z_ned_only(plant):
    fb, x, u = plant.free_body()
    assert isinstance(fb, Plant) and type(fb) is type(plant)
    xdot = fb.rhs(0.0, x, u, np.empty(fb.N_STATES))
    dcm = frames.dcm_frd_from_ned(x[rigid_body.QUAT])  # R_E^B: NED -> FRD
    v, w = x[rigid_body.VEL_FRD], x[rigid_body.OMEGA_FRD]
    a_ned = dcm.T @ (xdot[rigid_body.VEL_FRD] + np.cross(w, v))  # inertial acceleration, NED
    g = fb.g_mps2
    np.testing.assert_allclose(a_ned, [0.0, 0.0, g], rtol=0.0, atol=1e-12 * max(g, 1.0))
    np.testing.assert_allclose(xdot[rigid_body.POS_NED], dcm.T @ v, rtol=1e-14, atol=1e-12)
    np.testing.assert_allclose(
        fb.specific_force_frd_mps2(0.0, x, u), 0.0, atol=1e-12 * max(g, 1.0)
    )
    # torque-free Euler equations: J ω̇ + ω × J ω = 0
    j = fb.mass_props.inertia_frd_kgm2
    resid = j @ xdot[rigid_body.OMEGA_FRD] + np.cross(w, j @ w)
    assert np.max(np.abs(resid)) <= 1e-12 * np.max(np.abs(np.cross(w, j @ w))), resid


@pytest.mark.parametrize("plant", PLANTS, ids=IDS)
def test_free_body_conserves_energy_and_angular_momentum(plant):
    fb, x, u = plant.free_body()
    j = fb.mass_props.inertia_frd_kgm2
    g = fb.g_mps2

    def invariants(s):
        v, w = s[rigid_body.VEL_FRD], s[rigid_body.OMEGA_FRD]
        return (0.5 * v @ v - g * s[2], 0.5 * w @ j @ w, np.linalg.norm(j @ w))

    def v_ned(s):
        return frames.dcm_frd_from_ned(s[rigid_body.QUAT]).T @ s[rigid_body.VEL_FRD]

    e0, v0 = invariants(x), v_ned(x)
    dt, n = 0.01, 200
    for k in range(n):
        fb.step(k * dt, x, u, dt)
    e1, v1 = invariants(x), v_ned(x)
    speed0 = float(np.linalg.norm(v0))
    # translational energy per unit mass [J/kg]; rotational energy [J];
    # |angular momentum| [N m s]
    assert e1[0] == pytest.approx(e0[0], rel=1e-9, abs=1e-9 * speed0**2)
    assert e1[1] == pytest.approx(e0[1], rel=1e-9)
    assert e1[2] == pytest.approx(e0[2], rel=1e-9)
    # momentum: horizontal velocity over ground unchanged, vertical gains g t
    np.testing.assert_allclose(
        v1, v0 + np.array([0.0, 0.0, g * n * dt]), rtol=0.0, atol=1e-9 * max(speed0, 1.0)
    )


@pytest.mark.parametrize("plant", PLANTS, ids=IDS)
def test_wind_hook_is_one_pair_in_ned_mps(plant):
    """``set_wind_ned_mps``/``wind_ned_mps(t)`` in every plant; a plant without air refuses a
    non-zero wind."""
    x0, u0 = plant.initial_state_and_inputs(InitialCondition())
    try:
        plant.set_wind_ned_mps([3.0, -4.0, 0.5])
    except ValueError as exc:
        assert "wind" in str(exc)
        return
    try:
        np.testing.assert_array_equal(plant.wind_ned_mps(0.0), [3.0, -4.0, 0.5])
        np.testing.assert_array_equal(plant.wind_ned_mps(12.5), [3.0, -4.0, 0.5])  # steady
        out = plant.flight_outputs(0.0, x0)
        # the wind enters the air data: airspeed is |v_frd − R w_ned|
        v_air = x0[rigid_body.VEL_FRD] - frames.dcm_frd_from_ned(x0[rigid_body.QUAT]) @ np.array(
            [3.0, -4.0, 0.5]
        )
        assert out.airspeed_mps == pytest.approx(np.linalg.norm(v_air), rel=1e-12, abs=1e-12)
    finally:
        plant.set_wind_ned_mps([0.0, 0.0, 0.0])
    np.testing.assert_array_equal(plant.wind_ned_mps(0.0), 0.0)
