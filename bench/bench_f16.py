"""Benchmark: steps per second of our F-16 (config/vehicles/f16.yaml, Stevens & Lewis tables) vs
JSBSim's own ``f16`` aircraft, stepped in the same run at the same dt and flight condition.

Ours: the F-16 trimmed level at 10 000 ft, 502 ft/s (153.0 m/s), one Python call per step as the
simulator does, the whole model per step (the book's ADC air data, table-lookup aerodynamics with
its CG transfer, thrust tables at the engine-power state, power lag, engine gyroscopic moment,
6-DOF rigid body, RK4 with four derivative evaluations):

* ``f16_step``: ``plant.step(t, x, u, dt)``, the compiled table path
  (:mod:`flight_sim.fixed_wing_power_lag`, :mod:`flight_sim.aero.table_kernels`);
* ``f16_step_generic``: the same plant on its Python path (``with_compiled(False)``), the path the
  F-16 had before;
* ``f16_tables_throttle_alpha_dot_step``: the same tables with a throttle engine
  (:class:`flight_sim.propulsion.ThrottleThrust`, 13 states) and α̇ terms added to C_Z and C_m
  (synthetic values, :func:`_tables_throttle_alpha_dot`), trimmed at the same condition: the
  table kernel of :mod:`flight_sim.fixed_wing_table` with its exact α̇ solve; before issue 13's
  last item this configuration stepped on the Python path, timed as
  ``f16_tables_throttle_alpha_dot_step_generic``.

Peer: JSBSim 1.3.3's bundled ``aircraft/f16`` copied into a temporary JSBSim root with every
top-level ``<input>``/``<output>`` element removed (no socket, no file: bench/jsbsim_peer.py),
initialised in the air at the same altitude and true airspeed with its engine running, trimmed
(``simulation/do_simple_trim = 1``), then ``fdm.run()`` timed at the same dt.  JSBSim's F-16 is a
larger model (its own aerodynamic tables, FCS with the flight-control law, landing gear, F100
turbine engine, atmosphere, round rotating Earth); the comparison is of one step of each
program's F-16 as a user would run it.

Prints ``BENCH <name> ours=... peer=... ratio=... unit=steps/s`` (best of REPEATS timed runs, the
two programs timed in turns).  The rates are steps per CPU second of the stepping thread
(``time.thread_time``): on the shared 2-core machine the wall-clock rates of either program moved
by 2× from run to run with the other sessions' load (time spent waiting for a core is not the
program's), so the ratio of wall rates went from 2.0 to 4.5 for the same code; a comment line gives
the wall-clock rates too.
"""

import contextlib
import os
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from jsbsim_peer import _write_isolated_root  # noqa: E402 (bench dir on sys.path first)

from flight_sim.aero.table_model import (  # noqa: E402 (bench dir on sys.path first)
    Table,
    TableAeroModel,
    Term,
)
from flight_sim.constants import FT_M  # noqa: E402 (bench dir on sys.path first)
from flight_sim.fixed_wing import FixedWingPlant  # noqa: E402 (bench dir on sys.path first)
from flight_sim.propulsion import ThrottleThrust  # noqa: E402 (bench dir on sys.path first)
from flight_sim.trim import TrimSpec, trim  # noqa: E402 (bench dir on sys.path first)
from flight_sim.vehicle import load_vehicle  # noqa: E402 (bench dir on sys.path first)

DT_S = 1.0 / 120.0  # JSBSim's default step
DURATION_S = 25.0  # simulated seconds per timed run (3 000 steps; the Python path 30)
REPEATS = 8
ALTITUDE_FT = 10_000.0
AIRSPEED_FTPS = 502.0


def _tables_throttle_alpha_dot(f16):
    """The F-16's tables with α̇ terms (C_Zα̇(α), C_mα̇(α); synthetic values of the usual size)
    and a throttle engine of about the F-16's military thrust, on the compiled table path."""
    a = f16.aero
    alpha = tuple(np.radians([-10.0, 10.0, 45.0]))
    czad = Table("czad", ("alpha",), (np.array(alpha),), np.array([-1.5, -1.8, -1.0]))
    cmad = Table("cmad", ("alpha",), (np.array(alpha),), np.array([-4.0, -6.0, -3.0]))
    terms = dict(a.terms)
    terms["cz"] = terms["cz"] + (Term(czad, ("alpha_dot_hat",)),)
    terms["cm"] = terms["cm"] + (Term(cmad, ("alpha_dot_hat",)),)
    aero = TableAeroModel(
        s_ref_m2=a.s_ref_m2,
        b_ref_m=a.b_ref_m,
        c_ref_m=a.c_ref_m,
        x_ref_m=a.x_ref_m,
        terms=terms,
        x_cg_m=a.x_cg_m,
        out_of_range=a.out_of_range,
    )
    return FixedWingPlant(
        name="f16_tables_throttle_alpha_dot",
        mass_props=f16.mass_props,
        aero=aero,
        propulsion=ThrottleThrust(max_thrust_n=64e3, density_exponent=0.7),
        actuators=f16.actuators,
        validity=f16.validity,
        g_mps2=f16.g_mps2,
        atmosphere_model=f16.atmosphere_model,
    )


def _trimmed(plant):
    point = trim(plant, TrimSpec(airspeed_mps=AIRSPEED_FTPS * FT_M, altitude_m=ALTITUDE_FT * FT_M))
    x = np.array(point.state)
    u = np.array(point.controls)
    u[0] += 0.002  # a small elevator offset so the run is not a fixed point
    return x, u


def _setup():
    plant = load_vehicle("f16")
    x, u = _trimmed(plant)
    return plant, x, u


def _timed(step, x0, u, n):
    """(steps per wall second, steps per CPU second of this thread) of ``n`` steps from ``x0``."""
    x = x0.copy()
    t, t0, c0 = 0.0, time.perf_counter(), time.thread_time()
    for _ in range(n):
        step(t, x, u, DT_S)
        t += DT_S
    rates = n / (time.perf_counter() - t0), n / max(time.thread_time() - c0, 1e-9)
    assert np.all(np.isfinite(x)), x
    return rates


def _timed_peer(run, n):
    """The same for JSBSim's ``fdm.run``."""
    t0, c0 = time.perf_counter(), time.thread_time()
    for _ in range(n):
        run()
    return n / (time.perf_counter() - t0), n / max(time.thread_time() - c0, 1e-9)


@contextlib.contextmanager
def _jsbsim_f16():
    """A trimmed JSBSim ``f16`` in a temporary root and cwd (no I/O elements, no banner)."""
    os.environ["JSBSIM_DEBUG"] = "0"
    import jsbsim

    old_cwd = os.getcwd()
    with tempfile.TemporaryDirectory(prefix="jsbsim_f16_") as tmp:
        removed = _write_isolated_root(tmp, "f16")
        os.chdir(tmp)
        try:
            fdm = jsbsim.FGFDMExec(tmp)
            fdm.set_debug_level(0)
            if not fdm.load_model("f16"):
                raise RuntimeError("JSBSim could not load aircraft 'f16'")
            fdm.set_dt(DT_S)
            fdm["ic/h-sl-ft"] = ALTITUDE_FT
            fdm["ic/vt-fps"] = AIRSPEED_FTPS
            fdm["ic/gamma-deg"] = 0.0
            fdm["ic/psi-true-deg"] = 0.0
            fdm["propulsion/set-running"] = -1
            fdm["fcs/throttle-cmd-norm[0]"] = 0.5
            fdm["gear/gear-cmd-norm"] = 0.0
            if not fdm.run_ic():
                raise RuntimeError("JSBSim run_ic() failed")
            trimmed = True
            try:
                fdm["simulation/do_simple_trim"] = 1
            except Exception as exc:  # JSBSim raises on a trim failure: time it untrimmed, say so
                trimmed = False
                print(f"# bench_f16: JSBSim trim failed ({exc}); timing the untrimmed f16")
            yield fdm, removed, trimmed
            del fdm
        finally:
            os.chdir(old_cwd)


def main():
    """Ours and the peer timed in turns (REPEATS rounds, best of each): on a shared machine the
    load changes from second to second, and interleaving lets both see the same conditions."""
    n = int(round(DURATION_S / DT_S))
    plant, x0, u = _setup()
    assert plant.has_compiled_step, "the F-16 should step on the compiled table path"
    generic = plant.with_compiled(False)
    plant.step(0.0, x0.copy(), u, DT_S)  # compile / load from the cache outside the timing
    other = _tables_throttle_alpha_dot(plant)
    assert other.has_compiled_step, "the throttle + alpha-dot table plant should be compiled"
    other_generic = other.with_compiled(False)
    x1, u1 = _trimmed(other)
    other.step(0.0, x1.copy(), u1, DT_S)
    with _jsbsim_f16() as (fdm, removed, trimmed):
        run = fdm.run
        for _ in range(100):  # warm-up
            run()
        peer = ours = slow = other_fast = other_slow = np.zeros(2)  # best (wall, CPU) steps/s
        for _ in range(REPEATS):
            peer = np.maximum(peer, _timed_peer(run, n))
            ours = np.maximum(ours, _timed(plant.step, x0, u, n))
            slow = np.maximum(slow, _timed(generic.step, x0, u, n // 100))
            other_fast = np.maximum(other_fast, _timed(other.step, x1, u1, n))
            other_slow = np.maximum(other_slow, _timed(other_generic.step, x1, u1, n // 100))
        vt = fdm["velocities/vt-fps"]
        h = fdm["position/h-sl-ft"]
    print(
        f"# JSBSim f16: {removed} top-level <input>/<output> element(s) removed, "
        f"trim {'ok' if trimmed else 'failed'}, after the runs VT {vt:.0f} ft/s, h {h:.0f} ft"
    )
    print(
        f"# wall clock: ours {ours[0]:.0f}, generic {slow[0]:.0f}, JSBSim {peer[0]:.0f} steps/s "
        f"(ratio {ours[0] / peer[0]:.2f}); BENCH lines: CPU time of the stepping thread"
    )
    for name, value in (
        ("f16_step", ours[1]),
        ("f16_step_generic", slow[1]),
        ("f16_tables_throttle_alpha_dot_step", other_fast[1]),
        ("f16_tables_throttle_alpha_dot_step_generic", other_slow[1]),
    ):
        print(
            f"BENCH {name} ours={value:.0f} peer={peer[1]:.0f} ratio={value / peer[1]:.2f} "
            "unit=steps/s"
        )


if __name__ == "__main__":
    main()
