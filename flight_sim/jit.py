"""The project's one numba switch: compile kernels (deterministic, cached), their Python twins, and
the cache stamp that covers every kernel source file.

* :func:`jit` compiles a plain-Python kernel with ``numba.njit(cache=True)`` (no ``fastmath``, no
  parallelism: the same results run after run) when numba is installed and the environment variable
  ``FLIGHT_SIM_JIT`` is not ``"0"``; otherwise it returns the function unchanged
  (:data:`HAVE_NUMBA`).
* :func:`python_twin` gives the all-Python twin of a kernel (every compiled kernel it calls
  replaced by its Python source), the reference the physics tests check the compiled kernels
  against.

Cache stamp
-----------
numba's on-disk cache checks only the source file of the cached function itself, not of the kernels
it calls or inlines (the vehicle steps inline :func:`flight_sim.kernels.rk4_step` and call the
kernels of ``kernels``), so an edit of a called kernel alone would leave its callers running the
old code.  This module therefore stamps every cached kernel of the project with one hash of the
contents of *all* kernel source files (:class:`_ProjectCacheLocator`): an edit of any of them
recompiles every kernel on the next start (a few seconds, once).
"""

from __future__ import annotations

import glob
import hashlib
import os
import types
from collections.abc import Callable
from typing import Any, TypeVar, cast

#: Any function (a kernel keeps its signature through :func:`jit` and :func:`python_twin`).
F = TypeVar("F", bound=Callable[..., Any])

numba: Any
_numba_caching: Any
_Dispatcher: Any
try:  # numba is optional: without it every kernel runs as plain Python.
    import numba
    from numba.core import caching as _numba_caching
    from numba.core.dispatcher import Dispatcher as _Dispatcher

    HAVE_NUMBA = os.environ.get("FLIGHT_SIM_JIT", "1") != "0"
except ImportError:  # pragma: no cover - depends on the install
    numba = None
    _numba_caching = None
    _Dispatcher = ()
    HAVE_NUMBA = False

#: Package directories whose kernel sources stamp every cached kernel (see the module docstring).
_PROJECT_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
_KERNEL_PACKAGES = ("flight_sim", "flight_control")
_KERNEL_MARK = "jit("


def kernel_source_files() -> list[str]:
    """Sorted paths of the project's source files that define compiled kernels (contain ``jit(``).

    Every ``.py`` file under ``flight_sim/`` and ``flight_control/`` (``nodes/`` included, though
    none defines a kernel today) whose text contains ``jit(``; the set is the same in every
    process, so every process computes the same cache stamp.
    """
    out = []
    for pkg in _KERNEL_PACKAGES:
        for path in glob.glob(os.path.join(_PROJECT_ROOT, pkg, "**", "*.py"), recursive=True):
            try:
                with open(path, encoding="utf-8") as fh:
                    if _KERNEL_MARK in fh.read():
                        out.append(path)
            except OSError:  # pragma: no cover - a file removed while scanning
                continue
    return sorted(out)


_STAMP: list[bytes] = []


def kernel_source_stamp() -> bytes:
    """SHA-256 over the paths and contents of :func:`kernel_source_files`, computed once per
    process."""
    if not _STAMP:
        digest = hashlib.sha256()
        for path in kernel_source_files():
            digest.update(os.path.relpath(path, _PROJECT_ROOT).encode())
            with open(path, "rb") as fh:
                digest.update(fh.read())
        _STAMP.append(digest.digest())
    return _STAMP[0]


if _numba_caching is not None:

    class _ProjectCacheLocator(_numba_caching.InTreeCacheLocator):
        """numba's in-tree cache locator (``__pycache__`` beside the source), stamped with the
        contents of every project kernel file instead of the function's own file only.

        numba keeps a cache index per function holding a hash of its source file and discards the
        index when the hash changes; a kernel that calls (or inlines) kernels of other files would
        otherwise keep old code after those files change.  Only this project's files use it; with
        ``NUMBA_CACHE_DIR`` set or a read-only ``__pycache__`` (an installed copy), numba's own
        locators (and their per-file stamp) apply.
        """

        def get_source_stamp(self) -> bytes:
            return kernel_source_stamp()

        @classmethod
        def from_function(cls, py_func: Callable[..., Any], py_file: str) -> Any:
            if numba.config.CACHE_DIR:
                return None
            path = os.path.abspath(py_file)
            if not any(
                path.startswith(os.path.join(_PROJECT_ROOT, pkg) + os.sep)
                for pkg in _KERNEL_PACKAGES
            ):
                return None
            return super().from_function(py_func, py_file)

    if _ProjectCacheLocator not in _numba_caching.CacheImpl._locator_classes:
        _numba_caching.CacheImpl._locator_classes.insert(0, _ProjectCacheLocator)


def jit(fn: F, inline: bool = False) -> F:
    """Compile ``fn`` with numba (deterministic options, cached) when available, else return it.

    ``inline=True`` asks numba to inline ``fn`` into jitted callers at the IR level (needed where a
    jitted function is passed as an argument, see the module docstring).
    """
    if HAVE_NUMBA:
        return numba.njit(
            cache=True, fastmath=False, error_model="numpy", inline="always" if inline else "never"
        )(fn)
    return fn


_TWINS: dict[int, tuple[Callable[..., Any], types.FunctionType]] = {}


def python_twin(fn: F) -> F:
    """All-Python twin of the kernel ``fn``: its source, with every compiled kernel it refers to by
    a global name replaced (recursively) by that kernel's own twin.  ``fn`` itself without numba.

    The physics tests run these twins as the reference the compiled kernels are checked against.
    Kernels reached through a module attribute (``module.kernel``) are not replaced: kernel sources
    name the kernels they call directly.
    """
    fn = getattr(fn, "py_func", fn)
    if not HAVE_NUMBA:
        return fn
    key = id(fn)
    if key in _TWINS:
        return cast(F, _TWINS[key][1])
    glb = dict(fn.__globals__)
    twin = types.FunctionType(fn.__code__, glb, fn.__name__, fn.__defaults__, fn.__closure__)
    twin.__doc__ = fn.__doc__
    twin.__qualname__ = fn.__qualname__
    _TWINS[key] = (fn, twin)  # before recursing: holds fn (stable id) and ends self-reference
    for name in fn.__code__.co_names:
        value = glb.get(name)
        if isinstance(value, _Dispatcher):
            glb[name] = python_twin(value)
    return cast(F, twin)
