"""Compiled path of every table-lookup fixed wing: one right-hand side kernel
:func:`tab_plant_rhs` for a :class:`~flight_sim.aero.table_model.TableAeroModel` with any engine a
vehicle file allows, with or without α̇ terms, its RK4 step and run, and the parameter packer
:func:`pack_table_params`.  :class:`flight_sim.fixed_wing.FixedWingPlant` takes this path for
every table model (13 states), :class:`flight_sim.fixed_wing_power_lag.PowerLagFixedWingPlant`
with the engine power as the 14th state; the plants hold the packed parameters
(``kernel_params()``, ``compiled_kernel == "table"``).

Size: over 400 lines because the kernel, its parameter layout (the ``F_*``, ``I_*`` and ``W_*``
offsets) and the packer that fills that layout are one unit: apart, a change of the layout would
have to be made in two files at once.

What the kernel does, per derivative: air data (steady wind held in the parameters; the book's
ADC atmosphere or the US76 table, then the density / sound-speed overrides;
:func:`flight_sim.kernels.airspeed_alpha_beta`), the table build-up
(:mod:`flight_sim.aero.table_kernels`) with the body rates relative to the air mass (gust rates,
MIL-F-8785C 3.7.2.2), the CG transfer, the thrust of the engine kind (:data:`ENGINE_KINDS`), the
engine's gyroscopic moment, the rigid body (:func:`flight_sim.kernels.rigid_body_derivatives`),
the exact α̇ solve when the model has α̇ terms (:func:`flight_sim.kernels.alpha_dot_solve`, the
solve the stability-derivative kernel uses; derivation in the :mod:`flight_sim.fixed_wing`
docstring), and Ṗ for the engine-power state.  Its operations are those of the Python path
(``FixedWingPlant._rhs_generic`` with ``TableAeroModel.coefficients`` /
``alpha_dot_sensitivity`` and the engine's ``forces_moments_frd``) in the same order, so the two
agree to rounding (``test/unit/test_table_compiled.py``, ``test/unit/test_f16_compiled.py``).

Engines (``propulsion`` of the plant → kind):

* :class:`~flight_sim.propulsion_power_lag.PowerLagEngine` in the 14-state plant: thrust tables at
  the state's power P, Ṗ from the lag (``power_state``);
* the same engine in a 13-state plant: quasi-steady P = P_c(δt), or its held power
  (``power_quasi_steady``);
* :class:`~flight_sim.propulsion.ThrottleThrust` and
  :class:`~flight_sim.propulsion_vectored.VectoredThrust` (inclination, offsets, speed factor, or
  its T(V, h) table) in the layout ``T_*`` of :mod:`flight_sim.fixed_wing_kernels`
  (``throttle``);
* :class:`~flight_sim.propulsion.RocketThrust`, seed 000's law with the static pressure
  (``rocket``);
* :class:`~flight_sim.propulsion.NoThrust` (``none``).

What cannot be compiled (:func:`compiled_reason`): an ``atmosphere_model`` other than US76 or
:func:`~flight_sim.atmosphere_stevens_lewis.stevens_lewis_atmosphere` (a Python callable), a
propulsion object of another class, a term with more than
:data:`~flight_sim.aero.table_kernels.MAX_FACTORS` factors.  The plant then says why in one
warning line and steps on the Python path.
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np
import numpy.typing as npt

from flight_sim import kernels, propulsion_vectored, rigid_body
from flight_sim import propulsion as propulsion_module
from flight_sim.aero.table_kernels import (
    H_NAX,
    MAX_FACTORS,
    N_FACTORS,
    N_INPUTS,
    axis_cells,
    pack,
    table_eval,
    term_sums,
)
from flight_sim.aero.table_model import ALPHA_DOT_FACTOR, TableAeroModel
from flight_sim.atmosphere_kernel import shared_table, us76_table_eval
from flight_sim.atmosphere_stevens_lewis import stevens_lewis_atmosphere, stevens_lewis_eval
from flight_sim.fixed_wing_kernels import (
    N_THR,
    T_COS,
    T_EXP,
    T_KV,
    T_MAX,
    T_MAXTHR,
    T_MIN,
    T_NH,
    T_NV,
    T_RHOREF,
    T_SIN,
    T_VREF,
    T_XOFF,
    T_ZOFF,
)
from flight_sim.jit import jit
from flight_sim.kernels import (
    add_alpha_dot,
    airspeed_alpha_beta,
    alpha_dot_solve,
    ned_to_frd,
    normalize_quaternion,
    rigid_body_derivatives,
    rk4_run,
    rk4_step,
)
from flight_sim.propulsion_power_lag import (
    PowerLagEngine,
    commanded_power,
    power_rate,
    thrust_blend,
)
from flight_sim.propulsion_vectored import thrust_table_eval

_F64 = npt.NDArray[np.float64]
_I64 = npt.NDArray[np.int64]
#: The kernel's parameter tuple: (floats, ints, US76 table, inertia and its inverse (2, 3, 3)).
TableParams = tuple[_F64, _I64, _F64, _F64]

#: Index of the engine-power state in the 14-state plant (:mod:`flight_sim.fixed_wing_power_lag`).
POWER = rigid_body.N_STATES

#: Engine kinds (``ip[I_ENGINE]``; module docstring).
ENGINE_KINDS = ("power_state", "power_quasi_steady", "throttle", "rocket", "none")
E_POWER_STATE, E_POWER_QS, E_THROTTLE, E_ROCKET, E_NONE = range(5)

# Layout of the float parameters ``fp``: constants, the thrust block (N_THR, layout T_* of
# flight_sim.fixed_wing_kernels), the rocket block, inertia (9) and its inverse (9), then the
# packed breakpoints, values and term gains at the offsets held in ``ip``, the optional T(V, h)
# table, and the scratch.
(
    F_MASS,
    F_G,
    F_RHO_OVR,
    F_WN,
    F_WE,
    F_WD,
    F_A_OVR,
    F_ATM_SL,
    F_S,
    F_B,
    F_C,
    F_CM_CG,
    F_CN_CG,
    F_HE,
    F_THR_MIN,
    F_THR_MAX,
    F_THR_BRK,
    F_GEAR_LO,
    F_GEAR_HI,
    F_GEAR_OFF,
    F_PG,
    F_QG,
    F_RG,
    F_P_FIXED,
) = range(24)
F_THR = 24
# rocket: q_e,min, q_e,max [kg/s], g0 [m/s²], ISP [s], P_e [Pa], A_e [m²], z_T [m]
F_ROCKET = F_THR + N_THR
R_QMIN, R_QMAX, R_G0, R_ISP, R_PE, R_AE, R_ZOFF = range(7)
F_J = F_ROCKET + 7
F_JI = F_J + 9
F_HEADER = F_JI + 9
# Layout of the int parameters ``ip``: the packed thrust tables of a power-lag engine (idle,
# military, maximum), the wind flag, the scratch offset, the engine kind, the α̇ flag, the number
# of states, the offset of the T(V, h) table; then the packed tables and terms
# (flight_sim.aero.table_kernels.pack, header at I_TABLES).
I_IDLE, I_MIL, I_MAX, I_WIND, I_WORK, I_ENGINE, I_ADOT, I_NSTATES, I_THR_TAB = range(9)
I_TABLES = 9
# Scratch at the end of ``fp`` (from ``ip[I_WORK]``): inputs, factors, coefficients (6), force
# (3), moment (3), α̇ sensitivity (12: ∂C/∂α̇ (6), ∂F/∂α̇ (3), ∂M/∂α̇ (3)), then the axis cells
# (3 per packed axis).  In ``fp`` rather than an array of its own: each array of the parameter
# tuple costs ~50 ns to unbox per compiled call from Python (measured 2026-12-18), and the step
# is ~3 µs.
W_IN = 0
W_FAC = W_IN + N_INPUTS
W_COEF = W_FAC + N_FACTORS
W_FORCE = W_COEF + 6
W_MOM = W_FORCE + 3
W_SENS = W_MOM + 3
W_CELLS = W_SENS + 12


def tab_plant_rhs_py(t: float, x: _F64, u: _F64, params: TableParams, out: _F64) -> _F64:
    """ẋ (13,) or (14,) of the table-aero fixed wing; ``params`` from
    :func:`pack_table_params` (module docstring)."""
    fp, ip, atm, mats = params
    n_states = ip[I_NSTATES]
    if x.shape[0] < n_states or out.shape[0] < n_states or u.shape[0] < 4:
        # compiled code has no bounds checks: a 13-entry state would be read past its end
        raise ValueError("tab_plant_rhs: x and out need the plant's states (14 with power), u 4")
    work = fp[ip[I_WORK] :]
    # views of a (2, 3, 3) array: a reshape of fp costs a helper call per derivative, measured
    # 0.15 to 0.25 µs of a 1.3 µs derivative on the loaded machine
    inertia = mats[0]
    inertia_inv = mats[1]
    inputs = work[W_IN:W_FAC]
    factors = work[W_FAC:W_COEF]
    coef = work[W_COEF:W_FORCE]
    force = work[W_FORCE:W_MOM]
    moment = work[W_MOM:W_SENS]
    sens = work[W_SENS:W_CELLS]
    cells = work[W_CELLS:]
    if ip[I_WIND] != 0:  # steady wind in FRD (zero wind: the same numbers without the rotation)
        wfx, wfy, wfz = ned_to_frd(x, fp[F_WN], fp[F_WE], fp[F_WD])
        ua = x[7] - wfx
        va = x[8] - wfy
        wa = x[9] - wfz
    else:
        wfx = 0.0
        wfy = 0.0
        wfz = 0.0
        ua = x[7]
        va = x[8]
        wa = x[9]
    h = -x[2]
    if fp[F_ATM_SL] > 0.0:
        rho, a_snd, p_static = stevens_lewis_eval(h)
    else:
        rho, a_snd, p_static = us76_table_eval(h, atm)
    if fp[F_RHO_OVR] > 0.0:
        rho = fp[F_RHO_OVR]
    if fp[F_A_OVR] > 0.0:
        a_snd = fp[F_A_OVR]
    vel, alpha, beta = airspeed_alpha_beta(ua, va, wa)
    mach = vel / a_snd
    qbar = 0.5 * rho * vel * vel
    # table inputs (table_model.INPUTS order) and factors (table_model.FACTORS order)
    inputs[0] = alpha
    inputs[1] = beta
    inputs[2] = abs(beta)
    inputs[3] = mach
    inputs[4] = u[0]
    inputs[5] = u[1]
    inputs[6] = u[2]
    inputs[7] = h
    k_b = fp[F_B] / (2.0 * vel) if vel > 1e-6 else 0.0
    k_c = fp[F_C] / (2.0 * vel) if vel > 1e-6 else 0.0
    factors[0] = alpha
    factors[1] = beta
    factors[2] = mach
    factors[3] = u[0]
    factors[4] = u[1]
    factors[5] = u[2]
    factors[6] = 1.0 if beta >= 0.0 else -1.0
    factors[7] = 1.0 - beta * beta
    # damping with the body rates relative to the air mass (MIL-F-8785C 3.7.2.2)
    factors[8] = (x[10] - fp[F_PG]) * k_b
    factors[9] = (x[11] - fp[F_QG]) * k_c
    factors[10] = (x[12] - fp[F_RG]) * k_b
    factors[11] = 0.0  # alpha_dot_hat: the α̇ terms are packed apart (table_kernels)
    axis_cells(ip, I_TABLES, fp, inputs, cells)
    term_sums(ip, I_TABLES, fp, factors, cells, 0, coef)
    cm = coef[4] + fp[F_CM_CG] * coef[2]
    cn = coef[5] + fp[F_CN_CG] * coef[1]
    qs = qbar * fp[F_S]
    # thrust (module docstring): along (tx, 0, tz) FRD with pitching moment my_t about the CG
    kind = ip[I_ENGINE]
    tx = 0.0
    tz = 0.0
    my_t = 0.0
    power = 0.0
    if kind == E_POWER_STATE or kind == E_POWER_QS:
        if kind == E_POWER_STATE:
            power = x[POWER]
        elif fp[F_P_FIXED] >= 0.0:
            power = fp[F_P_FIXED]
        else:
            power = commanded_power(
                u[3],
                fp[F_THR_MIN],
                fp[F_THR_MAX],
                fp[F_THR_BRK],
                fp[F_GEAR_LO],
                fp[F_GEAR_HI],
                fp[F_GEAR_OFF],
            )
        t_mil = table_eval(ip[I_MIL], ip, I_TABLES, fp, cells)
        t_idle = table_eval(ip[I_IDLE], ip, I_TABLES, fp, cells) if power < 50.0 else 0.0
        t_max = table_eval(ip[I_MAX], ip, I_TABLES, fp, cells) if power >= 50.0 else 0.0
        tx = thrust_blend(power, t_idle, t_mil, t_max)
    elif kind == E_THROTTLE:  # VectoredThrust.forces_moments_frd (ThrottleThrust: ε = 0)
        tau = u[3]
        if tau < fp[F_THR + T_MIN]:
            tau = fp[F_THR + T_MIN]
        elif tau > fp[F_THR + T_MAXTHR]:
            tau = fp[F_THR + T_MAXTHR]
        nv = int(fp[F_THR + T_NV])
        if nv > 0:
            available = thrust_table_eval(fp, ip[I_THR_TAB], nv, int(fp[F_THR + T_NH]), vel, h)
        else:
            available = fp[F_THR + T_MAX] * (rho / fp[F_THR + T_RHOREF]) ** fp[F_THR + T_EXP]
            if fp[F_THR + T_KV] != 0.0:
                speed_factor = 1.0 + fp[F_THR + T_KV] * (vel - fp[F_THR + T_VREF])
                available *= speed_factor if speed_factor > 0.0 else 0.0
        thrust = tau * available
        tx = thrust * fp[F_THR + T_COS]
        tz = thrust * -fp[F_THR + T_SIN]
        my_t = fp[F_THR + T_ZOFF] * tx - fp[F_THR + T_XOFF] * tz
    elif kind == E_ROCKET:  # RocketThrust.thrust_n: q_e(τ) g0 ISP + (P_e − P_a) A_e
        tau = u[3]
        if tau < fp[F_THR_MIN]:
            tau = fp[F_THR_MIN]
        elif tau > fp[F_THR_MAX]:
            tau = fp[F_THR_MAX]
        r0 = F_ROCKET
        q_e = fp[r0 + R_QMIN] + tau * (fp[r0 + R_QMAX] - fp[r0 + R_QMIN])
        tx = q_e * fp[r0 + R_G0] * fp[r0 + R_ISP] + (fp[r0 + R_PE] - p_static) * fp[r0 + R_AE]
        my_t = tx * fp[r0 + R_ZOFF]
    force[0] = qs * coef[0] + tx
    force[1] = qs * coef[1]
    force[2] = qs * coef[2] + tz
    moment[0] = qs * fp[F_B] * coef[3]
    moment[1] = qs * fp[F_C] * cm + my_t
    moment[2] = qs * fp[F_B] * cn
    h_e = fp[F_HE]
    if h_e != 0.0:  # −ω × (h_E, 0, 0) (FixedWingPlant._gyro_moment)
        moment[1] += -x[12] * h_e
        moment[2] += x[11] * h_e
    mass = fp[F_MASS]
    rigid_body_derivatives(x, force, moment, mass, inertia, inertia_inv, fp[F_G], out)
    if ip[I_ADOT] != 0:  # TableAeroModel.alpha_dot_sensitivity, then the exact α̇ solve
        term_sums(ip, I_TABLES, fp, factors, cells, 6, sens)
        for i in range(6):
            sens[i] = sens[i] * k_c
        dcm = sens[4] + fp[F_CM_CG] * sens[2]
        dcn = sens[5] + fp[F_CN_CG] * sens[1]
        sens[6] = qs * sens[0]
        sens[7] = qs * sens[1]
        sens[8] = qs * sens[2]
        sens[9] = qs * fp[F_B] * sens[3]
        sens[10] = qs * fp[F_C] * dcm
        sens[11] = qs * fp[F_B] * dcn
        alpha_dot = alpha_dot_solve(
            ua, wa, wfx, wfy, wfz, x[10], x[11], x[12], out[7], out[9], sens[6], sens[8], mass
        )
        add_alpha_dot(alpha_dot, sens[6:9], sens[9:12], mass, inertia_inv, out)
    if kind == E_POWER_STATE:
        p_c = commanded_power(
            u[3],
            fp[F_THR_MIN],
            fp[F_THR_MAX],
            fp[F_THR_BRK],
            fp[F_GEAR_LO],
            fp[F_GEAR_HI],
            fp[F_GEAR_OFF],
        )
        out[POWER] = power_rate(power, p_c)
    return out


#: Compiled kernel (numba, cached); the same function without numba or with FLIGHT_SIM_JIT=0.
tab_plant_rhs = jit(tab_plant_rhs_py)


def _tab_rk4_step_src(
    t: float, x: _F64, u: _F64, params: TableParams, dt: float, work: _F64
) -> None:
    """One RK4 step (:func:`flight_sim.kernels.rk4_step`) over :func:`tab_plant_rhs`, then
    quaternion renormalization; x (13,) or (14,) in place, ``work`` (5, n).  Returns nothing:
    boxing the returned array back to Python cost 0.27 µs per call (measured 2026-12-18), the
    caller has x."""
    n = params[1][I_NSTATES]
    if x.shape[0] != n or work.shape[1] < n:
        raise ValueError("tab_rk4_step: x needs the plant's states (14 with power), work (5, n)")
    rk4_step(tab_plant_rhs, t, x, u, params, dt, work)
    normalize_quaternion(x)


def _tab_rk4_run_src(
    t0: float, x: _F64, u: _F64, params: TableParams, dt: float, n_steps: int, work: _F64
) -> _F64:
    """``n_steps`` RK4 steps with constant inputs; x in place."""
    return rk4_run(tab_rk4_step, t0, x, u, params, dt, n_steps, work)


tab_rk4_step = jit(_tab_rk4_step_src)
tab_rk4_run = jit(_tab_rk4_run_src)
#: Pure-Python twin of :func:`tab_rk4_step` (``kernels.python_twin``; the reference of tests).
tab_rk4_step_py = kernels.python_twin(tab_rk4_step)


# ----------------------------------------------------------------------------------------------
# Packing


def compiled_reason(plant: Any) -> str:
    """Why ``plant`` (a table-aero fixed wing) cannot take :func:`tab_plant_rhs`, or ''."""
    aero = plant.aero
    if not isinstance(aero, TableAeroModel):
        return f"aero model {type(aero).__name__} is not a TableAeroModel"
    if plant.atmosphere_model not in (None, stevens_lewis_atmosphere):
        name = getattr(plant.atmosphere_model, "__name__", "a callable")
        return f"atmosphere_model {name} is Python code (compiled: US76 or stevens_lewis)"
    prop = plant.propulsion
    kinds = (
        PowerLagEngine,
        propulsion_module.ThrottleThrust,
        propulsion_vectored.VectoredThrust,
        propulsion_module.RocketThrust,
        propulsion_module.NoThrust,
    )
    if not isinstance(prop, kinds):
        names = ", ".join(k.__name__ for k in kinds)
        return f"propulsion {type(prop).__name__} has no compiled kernel (compiled: {names})"
    for name, terms in aero.terms.items():
        for term in terms:
            n = len([f for f in term.factors if f != ALPHA_DOT_FACTOR])
            if n > MAX_FACTORS:
                return f"coefficient {name}: a term with {n} factors (compiled: {MAX_FACTORS})"
    return ""


def pack_table_params(plant: Any, *, power_state: bool) -> TableParams:
    """The parameter tuple of :func:`tab_plant_rhs_py` for ``plant`` (its aero a
    :class:`TableAeroModel`; ``power_state``: a :class:`PowerLagEngine` whose power is the 14th
    state).  Raises ValueError with :func:`compiled_reason` when it cannot be compiled."""
    reason = compiled_reason(plant)
    if reason:
        raise ValueError(reason)
    aero = plant.aero
    assert isinstance(aero, TableAeroModel)
    prop = plant.propulsion
    tables = aero.tables()
    clamp = [aero.out_of_range == "clamp"] * len(tables)
    n_aero = len(tables)
    cst = np.zeros(F_HEADER)
    thr_table: _F64 = np.zeros(0)
    cst[F_P_FIXED] = -1.0
    if isinstance(prop, PowerLagEngine):
        tables += [prop.idle, prop.mil, prop.max]
        clamp += [False, False, False]  # THRUST extrapolates (PowerLagEngine.thrust_n)
        kind = E_POWER_STATE if power_state else E_POWER_QS
        cst[F_THR_MIN], cst[F_THR_MAX], cst[F_THR_BRK] = (
            prop.throttle_min,
            prop.throttle_max,
            prop.throttle_break,
        )
        cst[F_GEAR_LO], cst[F_GEAR_HI], cst[F_GEAR_OFF] = (
            prop.gear_low_pct,
            prop.gear_high_pct,
            prop.gear_high_offset_pct,
        )
        if not power_state and prop.fixed_power_pct is not None:
            cst[F_P_FIXED] = prop.fixed_power_pct
    elif power_state:
        raise ValueError("power_state needs a PowerLagEngine")
    elif isinstance(prop, (propulsion_module.ThrottleThrust, propulsion_vectored.VectoredThrust)):
        kind = E_THROTTLE
        vec = (
            prop
            if isinstance(prop, propulsion_vectored.VectoredThrust)
            else propulsion_vectored.VectoredThrust(
                max_thrust_n=prop.max_thrust_n,
                rho_ref_kgpm3=prop.rho_ref_kgpm3,
                density_exponent=prop.density_exponent,
                offset_z_m=prop.offset_z_m,
                throttle_min=prop.throttle_min,
                throttle_max=prop.throttle_max,
            )
        )
        cst[F_THR : F_THR + N_THR] = vec.kernel_array()
        if vec.has_table:
            thr_table = np.asarray(vec.table_flat(), dtype=float)
    elif isinstance(prop, propulsion_module.RocketThrust):
        kind = E_ROCKET
        cst[F_THR_MIN], cst[F_THR_MAX] = prop.throttle_min, prop.throttle_max
        cst[F_ROCKET : F_ROCKET + 7] = (
            prop.mass_flow_min_kgps,
            prop.mass_flow_max_kgps,
            prop.g0_mps2,
            prop.isp_s,
            prop.exit_pressure_pa,
            prop.exit_area_m2,
            prop.offset_z_m,
        )
    else:  # NoThrust (compiled_reason refuses the rest)
        kind = E_NONE
    ints, floats = pack(tables, clamp, aero, int_base=I_TABLES, float_base=F_HEADER)
    d = aero.x_ref_m - aero.x_cg_m
    cst[F_MASS] = plant.mass_props.mass_kg
    cst[F_G] = plant.g_mps2
    rho_ovr, a_ovr = plant.density_override_kgpm3, plant.sound_speed_override_mps
    cst[F_RHO_OVR] = -1.0 if rho_ovr is None else rho_ovr
    cst[F_A_OVR] = -1.0 if a_ovr is None else a_ovr
    cst[F_WN : F_WD + 1] = plant.wind_ned_mps()
    cst[F_PG : F_RG + 1] = plant.gust_rates_frd_radps()
    cst[F_ATM_SL] = 1.0 if plant.atmosphere_model is stevens_lewis_atmosphere else 0.0
    cst[F_S], cst[F_B], cst[F_C] = aero.s_ref_m2, aero.b_ref_m, aero.c_ref_m
    cst[F_CM_CG] = -d / aero.c_ref_m
    cst[F_CN_CG] = d / aero.b_ref_m
    cst[F_HE] = plant.engine_momentum_x_kgm2ps
    cst[F_J:F_JI] = plant.mass_props.inertia_frd_kgm2.ravel()
    cst[F_JI:F_HEADER] = plant.mass_props.inertia_inv.ravel()
    n_work = W_CELLS + 3 * int(ints[H_NAX])
    fp = np.concatenate([cst, floats, thr_table, np.zeros(n_work)])
    head = np.zeros(I_TABLES, dtype=np.int64)
    if kind in (E_POWER_STATE, E_POWER_QS):
        head[I_IDLE], head[I_MIL], head[I_MAX] = n_aero, n_aero + 1, n_aero + 2
    head[I_WIND] = 1 if np.any(plant.wind_ned_mps() != 0.0) else 0
    head[I_THR_TAB] = F_HEADER + floats.size
    head[I_WORK] = F_HEADER + floats.size + thr_table.size
    head[I_ENGINE] = kind
    head[I_ADOT] = 1 if aero.has_alpha_dot_terms else 0
    head[I_NSTATES] = rigid_body.N_STATES + (1 if power_state else 0)
    ip = np.concatenate([head, ints]).astype(np.int64)
    mats = np.ascontiguousarray(
        np.stack([plant.mass_props.inertia_frd_kgm2, plant.mass_props.inertia_inv])
    )
    return fp, ip, np.ascontiguousarray(shared_table()), mats


def set_wind(params: TableParams, wind_ned_mps: _F64) -> None:
    """Write a new steady wind [m/s] NED into packed ``params`` in place."""
    params[0][F_WN : F_WD + 1] = wind_ned_mps
    params[1][I_WIND] = 1 if np.any(wind_ned_mps != 0.0) else 0


def set_gust_rates(params: TableParams, rates_frd_radps: _F64) -> None:
    """Write the air mass's angular velocity [rad/s] FRD into packed ``params`` in place."""
    params[0][F_PG : F_RG + 1] = rates_frd_radps


def compiled_params_or_none(
    plant: Any, compiled: bool, *, power_state: bool
) -> TableParams | None:
    """:func:`pack_table_params`, or None when ``compiled`` is False or the plant cannot be
    compiled: then one warning line says why (the plant steps on the Python path)."""
    if not compiled:
        return None
    reason = compiled_reason(plant)
    if reason:
        warnings.warn(
            f"{plant.name}: table plant on the Python path (~100x slower): {reason}",
            RuntimeWarning,
            stacklevel=3,
        )
        return None
    return pack_table_params(plant, power_state=power_state)
