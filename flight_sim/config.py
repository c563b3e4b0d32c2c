"""Loading and validating the project's YAML files (vehicles, gains, scenarios, models).

Every loader goes through :class:`ConfigReader`, so every error has one form,
``<file>: <key path>: <what is wrong> (allowed: <range>)``, raised as :class:`ConfigError`
before anything is built (nothing half-loaded).

Degrees may appear in YAML only under keys ending in ``_deg``; :meth:`ConfigReader.angle` converts
them on load, so the core only ever sees radians.
"""

from __future__ import annotations

import math
import os
from collections.abc import Collection, Mapping
from pathlib import Path
from typing import Any, overload

import yaml

from flight_sim.safe_yaml import YamlRefused, brief, load_text, read_text

REPO_ROOT = Path(__file__).resolve().parents[1]


class ConfigError(ValueError):
    """A configuration file is unreadable or invalid.  ``file`` and ``key`` name the culprit."""

    def __init__(self, file: str | os.PathLike[str], key: str | None, message: str) -> None:
        self.file = str(file)
        self.key = key
        self.reason = message
        where = f"{self.file}: {key}" if key else self.file
        super().__init__(f"{where}: {message}")


def config_dir() -> Path:
    """The ``config/`` directory: $FLIGHT_STACK_CONFIG, the source tree, or
    ``<prefix>/share/flight_stack/config``."""
    env = os.environ.get("FLIGHT_STACK_CONFIG")
    candidates = [Path(env)] if env else []
    candidates.append(REPO_ROOT / "config")
    # colcon install: <prefix>/lib/pythonX.Y/site-packages/flight_sim/config.py
    parents = Path(__file__).resolve().parents
    if len(parents) > 4:  # a source tree near / (e.g. /work/main) has fewer parents
        candidates.append(parents[4] / "share" / "flight_stack" / "config")
    for c in candidates:
        if c.is_dir():
            return c
    raise ConfigError(candidates[0], None, "no config directory found (set FLIGHT_STACK_CONFIG)")


def _exists(path: Path) -> bool:
    """Path.exists() that answers False instead of raising for names the OS refuses (too long, NUL
    byte)."""
    try:
        return path.exists()
    except (OSError, ValueError):
        return False


def resolve(name_or_path: str | os.PathLike[str], kind: str) -> Path:
    """A file named by stem (``b747_cruise``) under ``config/<kind>/`` or given as a path."""
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml") and _exists(p):
        return p
    if p.suffix in (".yaml", ".yml") or os.sep in str(name_or_path):
        raise ConfigError(p, None, "file not found")
    directory = config_dir() / kind
    candidate = directory / f"{name_or_path}.yaml"
    if _exists(candidate):
        return candidate
    known = sorted(f.stem for f in directory.glob("*.yaml")) if directory.is_dir() else []
    raise ConfigError(
        candidate,
        None,
        f"no {kind[:-1] if kind.endswith('s') else kind} named {brief(name_or_path)} (known: "
        f"{', '.join(known) or 'none'})",
    )


def load_yaml(path: str | os.PathLike[str]) -> dict[Any, Any]:
    """Parse a YAML mapping of plain data (:func:`flight_sim.safe_yaml.load_text`: no anchors or
    aliases, bounded size and depth); errors name the file."""
    path = Path(path)
    try:
        text = read_text(path)
        data = load_text(text)
    except OSError as exc:
        raise ConfigError(path, None, f"cannot read: {exc.strerror}") from None
    except UnicodeDecodeError as exc:
        raise ConfigError(path, None, f"not UTF-8 text (byte {exc.start})") from None
    except YamlRefused as exc:
        raise ConfigError(path, None, f"refused: {exc}") from None
    except yaml.YAMLError as exc:
        raise ConfigError(path, None, f"invalid YAML: {_yaml_error_text(exc)}") from None
    if not isinstance(data, dict):
        raise ConfigError(path, None, "top level must be a mapping")
    return data


def _yaml_error_text(exc: yaml.YAMLError) -> str:
    """PyYAML's error on one line: the problem and where (its own text spans several lines, with
    a snippet of the offending line)."""
    if isinstance(exc, yaml.MarkedYAMLError) and exc.problem_mark is not None:
        mark = exc.problem_mark
        context = f"{exc.context}: " if exc.context else ""
        return f"{context}{exc.problem} (line {mark.line + 1}, column {mark.column + 1})"
    return " ".join(str(exc).split())


_MISSING = object()


class ConfigReader:
    """Typed, range-checked access to one mapping of a YAML file.

    Track which keys were read; :meth:`finish` refuses keys nobody asked for (typos), so an unknown
    key is an error rather than silently ignored.
    """

    def __init__(self, data: Any, file: str | os.PathLike[str], prefix: str = "") -> None:
        if not isinstance(data, dict):
            raise ConfigError(file, prefix or None, "must be a mapping")
        self.data = data
        self.file = str(file)
        self.prefix = prefix
        self._used: set[str] = set()

    @classmethod
    def from_file(cls, path: str | os.PathLike[str]) -> ConfigReader:
        return cls(load_yaml(path), path)

    def key(self, name: str) -> str:
        return f"{self.prefix}.{name}" if self.prefix else name

    def error(self, name: str | None, message: str) -> ConfigError:
        return ConfigError(self.file, self.key(name) if name else (self.prefix or None), message)

    def has(self, name: str) -> bool:
        return name in self.data

    def raw(self, name: str, default: Any = _MISSING) -> Any:
        self._used.add(name)
        if name not in self.data:
            if default is _MISSING:
                raise self.error(name, "missing required key")
            return default
        return self.data[name]

    def number(
        self,
        name: str,
        default: Any = _MISSING,
        *,
        min: float | None = None,
        max: float | None = None,
        min_exclusive: bool = False,
        max_exclusive: bool = False,
    ) -> Any:
        """A finite float within [min, max] (``min_exclusive`` for > min, ``max_exclusive`` for
        < max); ``default`` (any type) when absent."""
        value = self.raw(name, default)
        if value is None and default is None:
            return None
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.error(name, f"must be a number, got {brief(value)}")
        value = float(value)
        if not math.isfinite(value):
            raise self.error(name, f"must be finite, got {brief(value)}")
        allowed = _range_text(min, max, min_exclusive, max_exclusive)
        if min is not None and (value < min or (min_exclusive and value == min)):
            raise self.error(name, f"{brief(value)} out of range (allowed: {allowed})")
        if max is not None and (value > max or (max_exclusive and value == max)):
            raise self.error(name, f"{brief(value)} out of range (allowed: {allowed})")
        return value

    def angle(
        self,
        name: str,
        default: Any = _MISSING,
        *,
        min_deg: float | None = None,
        max_deg: float | None = None,
    ) -> Any:
        """An angle given as ``<name>_deg`` (converted) or ``<name>_rad``; returns radians."""
        deg_key, rad_key = f"{name}_deg", f"{name}_rad"
        if deg_key in self.data:
            return math.radians(self.number(deg_key, min=min_deg, max=max_deg))
        if rad_key in self.data:
            lo = None if min_deg is None else math.radians(min_deg)
            hi = None if max_deg is None else math.radians(max_deg)
            return self.number(rad_key, min=lo, max=hi)
        if default is _MISSING:
            raise self.error(deg_key, f"missing required key ({deg_key} or {rad_key})")
        return default

    def string(
        self, name: str, default: Any = _MISSING, *, choices: Collection[str] | None = None
    ) -> str:
        value = self.raw(name, default)
        if not isinstance(value, str):
            raise self.error(name, f"must be a string, got {brief(value)}")
        if choices is not None and value not in choices:
            raise self.error(name, f"{brief(value)} is not one of {', '.join(choices)}")
        return value

    def boolean(self, name: str, default: Any = _MISSING) -> bool:
        value = self.raw(name, default)
        if not isinstance(value, bool):
            raise self.error(name, f"must be true or false, got {brief(value)}")
        return value

    def vector(self, name: str, length: int, default: Any = _MISSING) -> list[float]:
        value = self.raw(name, default)
        if not isinstance(value, (list, tuple)) or len(value) != length:
            raise self.error(name, f"must be a list of {length} numbers, got {brief(value)}")
        out = []
        for i, v in enumerate(value):
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise self.error(f"{name}[{i}]", f"must be a finite number, got {brief(v)}")
            out.append(float(v))
        return out

    @overload
    def section(self, name: str) -> ConfigReader: ...
    @overload
    def section(self, name: str, default: None) -> ConfigReader | None: ...
    @overload
    def section(self, name: str, default: Mapping[str, Any]) -> ConfigReader: ...

    def section(self, name: str, default: Any = _MISSING) -> ConfigReader | None:
        """A nested mapping as its own reader (key paths become ``name.sub``)."""
        value = self.raw(name, default)
        if value is default and default is not _MISSING and value is None:
            return None
        return ConfigReader(value, self.file, self.key(name))

    def finish(self) -> None:
        """Refuse keys that were never read (unknown keys / typos)."""
        # keys of a file may be of any type (``1:``, ``? [a, b]``): ordered by their text
        unknown = sorted(set(self.data) - self._used, key=str)
        if unknown:
            first = unknown[0]
            name = first if isinstance(first, str) and len(first) <= 60 else brief(first)
            raise self.error(
                name, f"unknown key (known here: {', '.join(sorted(self._used)) or 'none'})"
            )


def _range_text(
    lo: float | None, hi: float | None, lo_exclusive: bool, hi_exclusive: bool = False
) -> str:
    left = "(" if lo_exclusive else "["
    lo_s = "-inf" if lo is None else f"{lo:g}"
    hi_s = "inf" if hi is None else f"{hi:g}"
    return f"{left}{lo_s}, {hi_s}{')' if hi_exclusive else ']'}"
