"""Campaign files (``config/campaigns/*.yaml``): a scenario, its dispersions, a number of runs and
a seed (docs/campaigns.md).

Dispersions
-----------
Each entry of ``dispersions`` draws one number per run for a ``target``:

* ``vehicle.<key path>``: a number of the scenario's vehicle file (``vehicle.mass_kg``,
  ``vehicle.aero.CL_alpha``, ``vehicle.inertia.ixx_kgm2``), in the file's own unit;
* ``gains.<key path>``: a number of the gains file(s) the scenario's controllers load
  (``gains.roll.k_p``); every loaded gains file that has the key gets the value;
* ``initial.<name>``: a simulator ``initial.*`` parameter (``initial.altitude_m``,
  ``initial.bank_deg``), in the parameter's unit;
* ``wind.north_mps`` | ``wind.east_mps`` | ``wind.down_mps``: the steady wind (NED, air-mass
  velocity relative to Earth [m/s]);
* ``sensors.<sensor>.<key>``: a number of the ``sensors`` section of the scenario's vehicle file
  (``sensors.imu.gyro_noise_density_radps_rthz``, ``sensors.baro.offset_sigma_pa``,
  ``sensors.vanes.noise_sigma_deg``, ``sensors.gnss.rate_hz``), in the file's unit;
  ``sensors.seed``: the simulator's ``sensors.seed`` (the drawn value rounded to a whole
  number), the seed of every sensor draw (turn-on biases, scale factors, noise);
* ``environment.<setting>``: a numeric simulator ``environment.*`` setting (docs/environment.md:
  ``environment.turbulence_seed``, rounded to a whole number; ``environment.turbulence_w20_mps``,
  ``environment.shear_exponent``, ``environment.gust_length_m``), in the setting's unit.

``apply`` says what the drawn number d does to the nominal value v0: ``set`` (v = d, the default),
``scale`` (v = v0·d) or ``add`` (v = v0 + d).  Distributions (``dist``):

* ``normal``: ``mean``, ``std``;
* ``truncated_normal``: ``mean``, ``std``, ``low``, ``high`` (drawn by inverse CDF,
  :func:`truncated_normal`);
* ``uniform``: ``low``, ``high``;
* ``choice``: ``values`` (numbers), optional ``weights`` (normalised);
* ``correlated``: a group: ``members`` (each a ``target``, ``apply``, ``mean``, ``std``) and
  ``correlation`` (symmetric, unit diagonal, positive definite): d = mean + std ⊙ (L z), L the
  Cholesky factor of the correlation matrix, z standard normal.

Reproducibility: the draws of run i depend only on (``seed``, i): dispersion j of run i draws from
``numpy.random.default_rng(SeedSequence(seed, spawn_key=(i, j)))``, the spawn-key scheme of
``SeedSequence.spawn``, so run i can be repeated alone and adding a dispersion at the end of the
list leaves the draws of the others unchanged.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from scipy import special

from flight_sim.config import ConfigError, ConfigReader, resolve

DISTRIBUTIONS = ("normal", "truncated_normal", "uniform", "choice", "correlated")
APPLY = ("set", "scale", "add")
TARGET_KINDS = ("vehicle", "gains", "initial", "wind", "sensors", "environment")
WIND_AXES = {"north_mps": 0, "east_mps": 1, "down_mps": 2}
#: Most runs a campaign file may ask for (a campaign beyond this is split into several files).
MAX_RUNS = 10_000_000


def truncated_normal(u: float, mean: float, std: float, low: float, high: float) -> float:
    """The quantile at ``u`` in [0, 1) of the normal (``mean``, ``std``) truncated to [``low``,
    ``high``]: mean + std·Φ⁻¹(Φ(a) + u (Φ(b) − Φ(a))), a, b the standardized bounds (the
    distribution of ``scipy.stats.truncnorm``).  Computed on the side of the lower tail (bounds
    negated when a > 0), where Φ keeps its relative precision; ~1 µs against ~1 ms for
    ``truncnorm.ppf``."""
    a, b = (low - mean) / std, (high - mean) / std
    if a > 0.0:
        return 2.0 * mean - truncated_normal(
            1.0 - u, mean, std, 2.0 * mean - high, 2.0 * mean - low
        )
    fa, fb = special.ndtr(a), special.ndtr(b)
    x = mean + std * float(special.ndtri(fa + u * (fb - fa)))
    return min(max(x, low), high)


@dataclass(frozen=True)
class Member:
    """One dispersed parameter: ``target`` (see the module docstring), ``apply``."""

    target: str
    apply: str = "set"

    @property
    def kind(self) -> str:
        return self.target.split(".", 1)[0]

    @property
    def path(self) -> tuple[str, ...]:
        return tuple(self.target.split(".")[1:])


@dataclass(frozen=True)
class Dispersion:
    """One entry of ``dispersions``: its members (one, or a correlated group's) and how to draw.

    ``params``: the distribution's numbers (``mean``, ``std``, ``low``, ``high``, ``values``,
    ``weights``; for ``correlated`` ``mean``/``std`` per member and the Cholesky factor
    ``chol``)."""

    dist: str
    members: tuple[Member, ...]
    params: dict[str, Any]

    def draw(self, rng: np.random.Generator) -> list[float]:
        """One draw per member."""
        p = self.params
        if self.dist == "normal":
            return [float(rng.normal(p["mean"], p["std"]))]
        if self.dist == "truncated_normal":
            return [truncated_normal(rng.random(), p["mean"], p["std"], p["low"], p["high"])]
        if self.dist == "uniform":
            return [float(rng.uniform(p["low"], p["high"]))]
        if self.dist == "choice":
            i = int(rng.choice(len(p["values"]), p=p["weights"]))
            return [float(p["values"][i])]
        z = rng.standard_normal(len(self.members))
        d = np.asarray(p["mean"]) + np.asarray(p["std"]) * (p["chol"] @ z)
        return [float(v) for v in d]


@dataclass(frozen=True)
class Campaign:
    """A validated campaign file."""

    name: str
    scenario: str
    runs: int
    seed: int
    dispersions: tuple[Dispersion, ...]
    description: str = ""
    source: str = ""

    @property
    def members(self) -> tuple[Member, ...]:
        """Every dispersed parameter, in file order (the columns of the results)."""
        return tuple(m for d in self.dispersions for m in d.members)

    @property
    def parameter_names(self) -> tuple[str, ...]:
        return tuple(m.target for m in self.members)

    def draws(self, run: int) -> dict[str, float]:
        """The drawn numbers of run ``run`` (0-based): ``{target: d}`` (before ``apply``)."""
        if not 0 <= run < self.runs:
            raise ValueError(f"run {run} out of range [0, {self.runs - 1}]")
        out: dict[str, float] = {}
        for j, d in enumerate(self.dispersions):
            rng = np.random.default_rng(np.random.SeedSequence(self.seed, spawn_key=(run, j)))
            for m, v in zip(d.members, d.draw(rng), strict=True):
                out[m.target] = v
        return out


def campaign_path(name_or_path: str | os.PathLike[str]) -> Path:
    """A campaign by stem under ``config/campaigns`` or a path."""
    return resolve(name_or_path, "campaigns")


def _member(r: ConfigReader) -> Member:
    target = r.string("target")
    kind = target.split(".", 1)[0]
    if kind not in TARGET_KINDS or "." not in target or not all(target.split(".")):
        raise r.error(
            "target",
            f"{target!r} is not <kind>.<key> with kind one of {', '.join(TARGET_KINDS)}",
        )
    if kind == "wind" and target.split(".", 1)[1] not in WIND_AXES:
        raise r.error("target", f"wind targets are wind.{' | wind.'.join(WIND_AXES)}")
    if kind == "initial" and target.count(".") != 1:
        raise r.error("target", "initial targets are initial.<parameter> (one level)")
    if kind == "environment" and target.count(".") != 1:
        raise r.error("target", "environment targets are environment.<setting> (one level)")
    if kind == "sensors" and target != "sensors.seed" and target.count(".") != 2:
        raise r.error("target", "sensors targets are sensors.seed or sensors.<sensor>.<key>")
    apply = r.string("apply", "set", choices=APPLY) if r.has("apply") else "set"
    return Member(target, apply)


def _finite(r: ConfigReader, key: str, positive: bool = False) -> float:
    v = r.number(key)
    if not math.isfinite(v) or (positive and not v > 0.0):
        raise r.error(key, f"must be a finite number{' > 0' if positive else ''}, got {v!r}")
    return float(v)


def _dispersion(r: ConfigReader) -> Dispersion:
    dist = r.string("dist", choices=DISTRIBUTIONS)
    if dist == "correlated":
        raw = r.raw("members")
        if not isinstance(raw, list) or len(raw) < 2:
            raise r.error("members", "a correlated group needs a list of at least 2 members")
        members, means, stds = [], [], []
        for k, item in enumerate(raw):
            mr = ConfigReader(item, r.file, r.key(f"members[{k}]"))
            members.append(_member(mr))
            means.append(_finite(mr, "mean"))
            stds.append(_finite(mr, "std", positive=True))
            mr.finish()
        corr = r.raw("correlation")
        n = len(members)
        try:
            c = np.array(corr, dtype=float)
        except (TypeError, ValueError):
            raise r.error("correlation", "must be a matrix of numbers") from None
        if c.shape != (n, n) or not np.all(np.isfinite(c)):
            raise r.error("correlation", f"must be a {n}x{n} matrix of finite numbers")
        if not np.allclose(c, c.T, atol=0.0) or not np.allclose(np.diag(c), 1.0, atol=0.0):
            raise r.error("correlation", "must be symmetric with a unit diagonal")
        try:
            chol = np.linalg.cholesky(c)
        except np.linalg.LinAlgError:
            raise r.error("correlation", "is not positive definite") from None
        params: dict[str, Any] = {"mean": means, "std": stds, "chol": chol}
        r.finish()
        return Dispersion(dist, tuple(members), params)
    member = _member(r)
    if dist == "normal":
        params = {"mean": _finite(r, "mean"), "std": _finite(r, "std", positive=True)}
    elif dist == "truncated_normal":
        params = {
            "mean": _finite(r, "mean"),
            "std": _finite(r, "std", positive=True),
            "low": _finite(r, "low"),
            "high": _finite(r, "high"),
        }
        if not params["low"] < params["high"]:
            raise r.error("high", f"must be > low ({params['low']})")
    elif dist == "uniform":
        params = {"low": _finite(r, "low"), "high": _finite(r, "high")}
        if not params["low"] < params["high"]:
            raise r.error("high", f"must be > low ({params['low']})")
    else:
        values = r.raw("values")
        if (
            not isinstance(values, list)
            or not values
            or not all(
                isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
                for v in values
            )
        ):
            raise r.error("values", "must be a non-empty list of finite numbers")
        weights = r.raw("weights", None)
        if weights is None:
            w = np.full(len(values), 1.0 / len(values))
        else:
            try:
                w = np.array(weights, dtype=float)
            except (TypeError, ValueError):
                raise r.error("weights", "must be a list of numbers") from None
            if w.shape != (len(values),) or not np.all(np.isfinite(w)) or np.any(w < 0.0):
                raise r.error("weights", f"must be {len(values)} finite numbers >= 0")
            if not w.sum() > 0.0:
                raise r.error("weights", "must not all be zero")
            w = w / w.sum()
        params = {"values": [float(v) for v in values], "weights": w}
    r.finish()
    return Dispersion(dist, (member,), params)


def load_campaign(name_or_path: str | os.PathLike[str]) -> Campaign:
    """Read and validate a campaign file (stem under ``config/campaigns`` or a path).

    Errors are :class:`flight_sim.config.ConfigError` naming the file and the key.  The targets
    are checked against the scenario's files by :func:`flight_apps.campaign.apply.check_targets`.
    """
    path = campaign_path(name_or_path)
    r = ConfigReader.from_file(path)
    name = r.string("name")
    r.raw("description", None)
    r.raw("source", None)
    scenario = r.string("scenario")
    runs = r.number("runs", min=1, max=MAX_RUNS)
    if runs != int(runs):
        raise r.error("runs", f"must be a whole number, got {runs!r}")
    seed = r.raw("seed")
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        raise r.error("seed", f"must be a whole number >= 0, got {seed!r}")
    raw = r.raw("dispersions", [])
    if not isinstance(raw, list):
        raise r.error("dispersions", "must be a list")
    disp = tuple(
        _dispersion(ConfigReader(item, path, f"dispersions[{k}]")) for k, item in enumerate(raw)
    )
    targets = [m.target for d in disp for m in d.members]
    dup = sorted({t for t in targets if targets.count(t) > 1})
    if dup:
        raise r.error("dispersions", f"target(s) dispersed twice: {', '.join(dup)}")
    r.finish()
    return Campaign(
        name,
        scenario,
        int(runs),
        seed,
        disp,
        str(r.data.get("description", "")),
        str(path),
    )


__all__ = [
    "APPLY",
    "DISTRIBUTIONS",
    "Campaign",
    "ConfigError",
    "Dispersion",
    "Member",
    "campaign_path",
    "load_campaign",
]
