"""JSBSim peer for the benchmarks: steps per second of JSBSim's bundled Boeing 737 at a given dt.

Bench scripts run as ``python bench/bench_x.py``, so ``bench/`` is on ``sys.path`` and they import
this helper as ``from jsbsim_peer import jsbsim_steps_per_second``; :func:`best_steps_per_second`
times our side of such a comparison (a plant's ``step`` called from Python, as a simulator does).

Isolation (issue 2, section 4): JSBSim's bundled 737 declares network listeners (top-level
``<input port=...>`` elements: a telnet interface and a QTJSBSIM socket) and aircraft may declare
top-level ``<output>`` elements that write logs on load.  :func:`jsbsim_steps_per_second` therefore

* copies the 737 into a temporary JSBSim root directory and removes every ``<input>`` and
  ``<output>`` element that is a child of ``<fdm_config>`` (the I/O directives; the
  ``<input>``/``<output>`` tags *inside* flight-control components name properties, are no I/O, and
  are kept, otherwise the FCS would not load);
* sets ``JSBSIM_DEBUG=0`` before the executive is created (no console banner);
* runs with the temporary directory as the current directory and removes it afterwards,

so it opens no socket and leaves no file.  The initial condition is the 737's own ``cruise_init``
(30 000 ft, 750 ft/s, level) followed by JSBSim's full trim (``simulation/do_simple_trim = 1``);
the timed loop is ``fdm.run()`` only.
"""

import contextlib
import os
import shutil
import tempfile
import time
import xml.etree.ElementTree as ET

AIRCRAFT = "737"
INIT_FILE = "cruise_init"


def _jsbsim_root():
    import jsbsim

    return jsbsim.get_default_root_dir()


def _write_isolated_root(dst_root, aircraft=AIRCRAFT):
    """Create a JSBSim root in ``dst_root`` with a copy of ``aircraft`` stripped of its I/O
    elements.

    ``engine/`` and ``systems/`` are copied too, so that JSBSim resolves every path inside the
    root.  Returns the number of top-level ``<input>``/``<output>`` elements removed.
    """
    src_root = _jsbsim_root()
    src_dir = os.path.join(src_root, "aircraft", aircraft)
    dst_dir = os.path.join(dst_root, "aircraft", aircraft)
    shutil.copytree(src_dir, dst_dir)
    for sub in ("engine", "systems"):
        src = os.path.join(src_root, sub)
        if os.path.isdir(src):
            shutil.copytree(src, os.path.join(dst_root, sub))
    xml_path = os.path.join(dst_dir, aircraft + ".xml")
    tree = ET.parse(xml_path)
    root = tree.getroot()
    removed = 0
    for child in list(root):
        if child.tag in ("input", "output"):
            root.remove(child)
            removed += 1
    tree.write(xml_path, encoding="utf-8", xml_declaration=True)
    return removed


@contextlib.contextmanager
def _isolated_fdm(dt_s, aircraft=AIRCRAFT, init_file=INIT_FILE):
    """Context manager yielding a trimmed ``jsbsim.FGFDMExec`` running in a temporary root and
    cwd."""
    os.environ["JSBSIM_DEBUG"] = "0"
    import jsbsim

    old_cwd = os.getcwd()
    with tempfile.TemporaryDirectory(prefix="jsbsim_peer_") as tmp:
        _write_isolated_root(tmp, aircraft)
        os.chdir(tmp)
        try:
            fdm = jsbsim.FGFDMExec(tmp)
            fdm.set_debug_level(0)
            if not fdm.load_model(aircraft):
                raise RuntimeError(f"JSBSim could not load aircraft {aircraft!r}")
            fdm.set_dt(dt_s)
            fdm.load_ic(init_file, True)
            # Engines running, throttle mid-range, then a full trim at the cruise condition.
            fdm["propulsion/set-running"] = -1
            fdm["fcs/throttle-cmd-norm[0]"] = 0.6
            fdm["fcs/throttle-cmd-norm[1]"] = 0.6
            if not fdm.run_ic():
                raise RuntimeError("JSBSim run_ic() failed")
            try:
                fdm["simulation/do_simple_trim"] = 1
            except Exception as exc:  # JSBSim raises on a trim failure: run untrimmed but say so.
                print(f"# jsbsim_peer: trim failed ({exc}); timing the untrimmed cruise")
            yield fdm
            del fdm
        finally:
            os.chdir(old_cwd)


def jsbsim_steps_per_second(dt_s, duration_s):
    """Steps per second [1/s] of JSBSim's 737 (``fdm.run()`` at ``dt_s``) over ``duration_s`` sim
    time.

    Parameters
    ----------
    dt_s : float
        Integration step [s] (> 0), the same as the one our benchmark uses.
    duration_s : float
        Simulated time [s] to run (> 0); ``round(duration_s / dt_s)`` steps are timed.

    Returns
    -------
    float
        Wall-clock steps per second of the timed loop (best of the whole loop, one run).
    """
    if not (dt_s > 0.0 and duration_s > 0.0):
        raise ValueError(
            f"dt_s and duration_s must be > 0, got dt_s={dt_s!r}, duration_s={duration_s!r}"
        )
    n_steps = max(1, int(round(duration_s / dt_s)))
    with _isolated_fdm(dt_s) as fdm:
        run = fdm.run
        for _ in range(min(100, n_steps)):  # warm-up
            run()
        t0 = time.perf_counter()
        for _ in range(n_steps):
            run()
        elapsed = time.perf_counter() - t0
    return n_steps / elapsed


def best_steps_per_second(step, x0, u, dt_s, n_steps, repeats):
    """Steps per second [1/s] of ``step(t, x, u, dt_s)`` called ``n_steps`` times in a Python loop,
    the best of ``repeats`` timed runs, each from a copy of ``x0``.

    One untimed step first compiles the kernels or loads them from numba's cache.  Returns
    ``(best, x)``, ``x`` the state at the end of the last run (for a finiteness check)."""
    x = x0.copy()
    step(0.0, x, u, dt_s)
    best = 0.0
    for _ in range(repeats):
        x = x0.copy()
        t, t0 = 0.0, time.perf_counter()
        for _ in range(n_steps):
            step(t, x, u, dt_s)
            t += dt_s
        best = max(best, n_steps / (time.perf_counter() - t0))
    return best, x


if __name__ == "__main__":
    print(f"jsbsim 737 steps/s at dt=1/120 s: {jsbsim_steps_per_second(1.0 / 120.0, 20.0):.0f}")
