"""The lean compiled step of the fixed wing and the per-step entries
(flight_sim/fixed_wing_lean.py; the constant-force body's packed entry in flight_sim/kernels.py).

The lean kernel leaves out only terms that are exact zeros of the full kernel in its case, so the
reference here is the full kernel itself (:func:`flight_sim.fixed_wing_kernels.sd_rk4_step`,
whose physics the 747 and aero-form tests check against published numbers): the states must be
equal bit for bit, and the plant must fall back to the full kernel whenever a term is not a zero.
"""

from __future__ import annotations

import glob
import os

import numpy as np
import pytest

import test_aero_forms as forms  # the linear forms' shared 747 data (test/unit on pythonpath)
from conftest import REPO
from flight_sim import fixed_wing_lean, kernels, rigid_body
from flight_sim.fixed_wing import FixedWingPlant
from flight_sim.fixed_wing_kernels import (
    C_PG,
    O_CST,
    O_THR,
    T_KV,
    T_SIN,
    T_XOFF,
    sd_plant_rhs,
    sd_rk4_step,
)
from flight_sim.plant import ConstantForcePlant
from flight_sim.trim import trim
from flight_sim.vehicle import load_vehicle

DT_S = 1.0 / 120.0


def _b747():
    plant = load_vehicle("b747_cruise")
    point = trim(plant)
    u = np.array(point.controls)
    u[0] += 0.002  # off the fixed point (as bench/bench_fixed_wing.py)
    return plant, np.array(point.state), u


def _full_steps(plant, x, u, n, t0=0.0):
    work = kernels.rk4_work(13)
    for k in range(n):
        sd_rk4_step(t0 + k * DT_S, x, u, plant.kernel_params(), DT_S, work)
    return x


def test_the_747_steps_with_the_lean_kernel_bit_for_bit_as_the_full_one():
    plant, x0, u = _b747()
    assert plant._step_kernel is fixed_wing_lean.sd_step_lean
    plant.set_wind_ned_mps([4.0, -3.0, 0.5])
    xa = x0.copy()
    for k in range(2400):  # 20 s
        assert plant.step(k * DT_S, xa, u, DT_S) is xa
    xb = _full_steps(plant, x0.copy(), u, 2400)
    np.testing.assert_array_equal(xa, xb)
    xc = plant.run(0.0, x0.copy(), u, DT_S, 2400)
    np.testing.assert_array_equal(xc, xb)
    out_lean, out_full = np.empty(13), np.empty(13)
    assert plant.rhs(0.0, xb, u, out_lean) is out_lean
    sd_plant_rhs(0.0, xb, u, plant.kernel_params(), out_full)
    np.testing.assert_array_equal(out_lean, out_full)


def test_gust_rates_switch_to_the_full_kernel_and_back():
    plant, x0, u = _b747()
    plant.set_gust_rates_frd_radps([0.01, -0.02, 0.005])
    assert plant._step_kernel is fixed_wing_lean.sd_step_full
    xa = x0.copy()
    for k in range(600):
        plant.step(k * DT_S, xa, u, DT_S)
    np.testing.assert_array_equal(xa, _full_steps(plant, x0.copy(), u, 600))
    out_plant, out_full = np.empty(13), np.empty(13)
    assert plant.rhs(0.0, xa, u, out_plant) is out_plant
    np.testing.assert_array_equal(
        out_plant, sd_plant_rhs(0.0, xa, u, plant.kernel_params(), out_full)
    )
    calm = plant.step(0.0, x0.copy(), u, DT_S)
    plant.set_gust_rates_frd_radps([0.0, 0.0, 0.0])
    assert plant._step_kernel is fixed_wing_lean.sd_step_lean
    # the gust rates reach the damping terms: a different step than in calm air
    assert not np.array_equal(calm, plant.step(0.0, x0.copy(), u, DT_S))


@pytest.mark.parametrize(
    "index, value",
    [(O_THR + T_KV, 1e-3), (O_THR + T_SIN, 0.05), (O_THR + T_XOFF, 1.0), (O_CST + C_PG, 0.01)],
)
def test_lean_applies_refuses_each_term_it_leaves_out(index, value):
    plant, _, _ = _b747()
    flat, atm, work = plant.kernel_params()
    assert fixed_wing_lean.lean_applies((flat, atm, work))
    changed = flat.copy()
    changed[index] = value
    assert not fixed_wing_lean.lean_applies((changed, atm, work))


def test_acceleration_derivatives_use_the_full_kernel():
    plant, _ = forms._body_axis_si(X_udot=0.3 * 1.909e3, Z_udot=0.5 * 1.909e3, M_udot=-6.8e3)
    assert plant.has_compiled_step and plant._step_kernel is fixed_wing_lean.sd_step_full
    point = trim(plant)
    x0, u = np.array(point.state), np.array(point.controls)
    u[0] += 0.01
    xa = x0.copy()
    for k in range(600):
        plant.step(k * DT_S, xa, u, DT_S)
    np.testing.assert_array_equal(xa, _full_steps(plant, x0.copy(), u, 600))


def _vehicle_files():
    paths = glob.glob(os.path.join(REPO, "config", "vehicles", "*.yaml"))
    paths += glob.glob(os.path.join(REPO, "config", "vehicles", "literature", "*.yaml"))
    return sorted(paths)


def test_every_vehicle_file_steps_as_the_full_kernel():
    """Whatever kernel each vehicle file's plant picks, its steps are the full kernel's."""
    kinds = set()
    for path in _vehicle_files():
        plant = load_vehicle(path)
        if type(plant) is not FixedWingPlant or not plant.has_compiled_step:
            continue  # quadrotors, table and coefficient models, the engine-state plant
        kinds.add(plant._step_kernel)
        nominal = plant.nominal
        x0 = np.zeros(13)
        x0[2] = -nominal.altitude_m
        x0[3] = 1.0
        x0[7] = nominal.airspeed_mps
        x0[10:13] = (0.01, -0.005, 0.002)
        u = np.array([0.01, 0.005, -0.003, 0.5])
        xa = x0.copy()
        for k in range(240):
            plant.step(k * DT_S, xa, u, DT_S)
        np.testing.assert_array_equal(xa, _full_steps(plant, x0.copy(), u, 240), err_msg=path)
    assert kinds == {fixed_wing_lean.sd_step_lean, fixed_wing_lean.sd_step_full}


def test_step_entries_return_nothing_and_match_their_python_twins():
    plant, x0, u = _b747()
    params = plant.kernel_params()
    for entry, twin in (
        (fixed_wing_lean.sd_step_lean, fixed_wing_lean.sd_step_lean_py),
        (fixed_wing_lean.sd_step_full, fixed_wing_lean.sd_step_full_py),
    ):
        xa, xb = x0.copy(), x0.copy()
        for k in range(50):
            assert entry(k * DT_S, xa, u, params, DT_S) is None
            twin(k * DT_S, xb, u, params, DT_S)
        np.testing.assert_allclose(xa, xb, rtol=1e-15, atol=1e-15)


def _constant_force_plant():
    mp = rigid_body.MassProperties(
        1000.0, rigid_body.inertia_tensor(1000.0, 3000.0, 3500.0, ixz=150.0)
    )
    plant = ConstantForcePlant(mp, force_frd=(2000.0, 0.0, -9806.65), moment_frd=(1.0, -2.0, 0.5))
    x = np.zeros(13)
    x[3] = 1.0
    x[7:10] = (60.0, 0.0, 2.0)
    x[10:13] = (0.01, 0.02, -0.01)
    return plant, x


def test_constant_force_packed_step_is_the_tuple_step():
    plant, x0 = _constant_force_plant()
    xa, xb, xc = x0.copy(), x0.copy(), x0.copy()
    work = kernels.rk4_work(13)
    no_input = np.zeros(0)
    for k in range(1000):
        assert plant.step(k * 0.01, xa, no_input, 0.01) is xa
        kernels.rk4_constant_force_step(k * 0.01, xb, no_input, plant.kernel_params, 0.01, work)
    np.testing.assert_array_equal(xa, xb)
    for k in range(50):
        kernels.rk4_constant_force_step_packed_py(k * 0.01, xc, plant._packed, 0.01)
    np.testing.assert_allclose(xc, plant.run(0.0, x0.copy(), no_input, 0.01, 50), rtol=1e-15)


def test_constant_force_rhs_entry_is_the_tuple_rhs():
    plant, x0 = _constant_force_plant()
    out_plant, out_tuple = np.empty(13), np.empty(13)
    assert plant.rhs(0.0, x0, np.zeros(0), out_plant) is out_plant
    kernels.constant_force_rhs(0.0, x0, np.zeros(0), plant.kernel_params, out_tuple)
    np.testing.assert_array_equal(out_plant, out_tuple)


def test_constant_force_in_place_change_reaches_both_paths():
    plant, x0 = _constant_force_plant()
    plant.force_frd[0] = -500.0
    plant.moment_frd[2] = 3.0
    xa, xb = x0.copy(), x0.copy()
    plant.step(0.0, xa, np.zeros(0), 0.01)
    kernels.rk4_constant_force_step(
        0.0, xb, np.zeros(0), plant.kernel_params, 0.01, kernels.rk4_work(13)
    )
    np.testing.assert_array_equal(xa, xb)
    ref = ConstantForcePlant(
        plant.mass_props, force_frd=(-500.0, 0.0, -9806.65), moment_frd=(1.0, -2.0, 3.0)
    )
    np.testing.assert_array_equal(xa, ref.step(0.0, x0.copy(), np.zeros(0), 0.01))
