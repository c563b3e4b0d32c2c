"""Settings declared once: name, unit, range, default and a one-line doc per setting.
Size: :class:`Setting` holds every view of one setting (check, YAML, ROS parameter, CLI option,
docs row) so they cannot disagree; splitting it would undo exactly that.

A :class:`Setting` is the one source of a setting's limits; everything that checks or shows one is
produced from it, so the limits cannot disagree:

* the core's dataclasses check their fields with :meth:`SettingGroup.check` (or
  :meth:`Setting.check`);
* the YAML loaders read a section with :meth:`SettingGroup.read` through
  :class:`flight_sim.config.ConfigReader` (errors name the file, the key and the allowed range);
* the ROS nodes declare their parameters from :attr:`Setting.param`, :meth:`Setting.param_default`
  and :meth:`Setting.param_range` (the descriptor itself is made in the adapter layer,
  ``flight_ros.parameters.descriptor_from_setting``: the core imports no ROS module);
* the command-line tools add their options with :meth:`Setting.add_argument`;
* ``docs/settings.md`` is generated from the groups (``tools/settings_doc.py``).

Units: values are SI (radians) inside.  A setting whose file key ends in ``_deg`` (``_degps``)
while its name ends in ``_rad`` (``_radps``) is written in degrees in YAML and on the command line,
converted on load; such a key may also be written in radians (``<base>_rad``), checked against the
same range.

The plant core's own declarations (the simulator's settings) are in
:mod:`flight_sim.simulator_declarations`.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from flight_sim.config import ConfigReader

KINDS = ("float", "int", "bool", "str", "float_array", "str_array")
_MISSING = object()


class SettingError(ValueError):
    """A value refused by a :class:`Setting`; the message names the setting, the value and the
    range."""


def _g(v: object) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


@dataclass(frozen=True)
class Setting:
    """One setting.

    Attributes
    ----------
    name : str             the core's name, with its unit suffix (``bank_rad``, ``rate_hz``,
                           ``k_phi``)
    unit : str             SI unit of the value (``rad``, ``Hz``, ``m/s``, ``-``)
    doc : str              one line
    default : object       the core's default (None: no default, see ``doc``)
    kind : str             one of :data:`KINDS`
    min, max : float       range in SI (None: unbounded)
    min_exclusive, max_exclusive : bool
    choices : tuple        allowed values of a ``str`` setting
    read_only : bool       the ROS parameter cannot change after start-up
    file_key : str         YAML key ("" = ``name``); ``*_deg`` / ``*_degps`` keys hold degrees
    allow_inf : bool       +inf is accepted beyond the range and means "no limit"
    unset : object         the ROS parameter value meaning "not given" (the core's default applies)
    length : int           arrays: the required number of entries (None: any)
    param : str            ROS parameter name (set by the group: prefix + name or file key)
    param_in_file_units : bool  the ROS parameter is in the file's units (degrees), not SI
    """

    name: str
    unit: str
    doc: str
    default: Any = None
    kind: str = "float"
    min: float | None = None
    max: float | None = None
    min_exclusive: bool = False
    max_exclusive: bool = False
    choices: tuple[str, ...] = ()
    read_only: bool = False
    file_key: str = ""
    allow_inf: bool = False
    unset: Any = None
    length: int | None = None
    param: str = ""
    param_in_file_units: bool = False

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(
                f"setting {self.name}: kind {self.kind!r} is not one of {', '.join(KINDS)}"
            )
        if not self.param:
            object.__setattr__(self, "param", self.name)

    # ------------------------------------------------------------------ units
    @property
    def key(self) -> str:
        """The YAML key."""
        return self.file_key or self.name

    @property
    def scale(self) -> float:
        """File (and command-line) units per SI unit: 180/π for a degree key of a radian setting,
        else 1."""
        if self.key != self.name and (self.key.endswith("_deg") or self.key.endswith("_degps")):
            return 180.0 / math.pi
        return 1.0

    @property
    def file_unit(self) -> str:
        return (
            {"rad": "deg", "rad/s": "deg/s"}.get(self.unit, self.unit)
            if self.scale != 1.0
            else self.unit
        )

    def range_text(self, scale: float = 1.0) -> str:
        """The allowed range as the error messages print it, e.g. ``(0, 1000]``; ``scale`` per SI
        unit."""
        if self.kind not in ("float", "int"):
            return ", ".join(self.choices) if self.choices else ""
        lo_num, hi_num = self.bounds(scale)
        lo = "-inf" if lo_num is None else _g(lo_num)
        hi = "inf" if hi_num is None else _g(hi_num)
        text = (
            f"{'(' if self.min_exclusive else '['}{lo}, {hi}{')' if self.max_exclusive else ']'}"
        )
        return text + (" or inf (none)" if self.allow_inf else "")

    # ------------------------------------------------------------------ checking
    def bounds(self, scale: float = 1.0) -> tuple[float | None, float | None]:
        """``(lo, hi)`` in units of ``scale`` per SI unit (None = unbounded), rounded to 12 digits
        so that a bound written in degrees compares equal to itself after the conversion."""

        def conv(v: float | None) -> float | None:
            return None if v is None else (v if scale == 1.0 else float(f"{v * scale:.12g}"))

        return conv(self.min), conv(self.max)

    def in_range(self, value: float, scale: float = 1.0) -> bool:
        """True when a number (in units of ``scale``) lies in the range (``inf`` counts when
        ``allow_inf``)."""
        if self.allow_inf and value == math.inf:
            return True
        if not math.isfinite(value):
            return False
        lo, hi = self.bounds(scale)
        if lo is not None and (value < lo or (self.min_exclusive and value == lo)):
            return False
        return not (hi is not None and (value > hi or (self.max_exclusive and value == hi)))

    def check(self, value: Any, owner: str = "") -> Any:
        """``value`` (SI) converted to the setting's type; :class:`SettingError` naming the
        setting, the value and the allowed range if it is refused.  ``owner`` prefixes the name
        (``RollGains``)."""
        who = f"{owner}.{self.name}" if owner else self.name
        if self.kind in ("float", "int"):
            if (
                isinstance(value, bool)
                or not isinstance(value, (int, float))
                or math.isnan(value)
                or (math.isinf(value) and not (self.allow_inf and value > 0))
            ):
                raise SettingError(
                    f"{who} must be a finite number, got {value!r} (allowed: {self.range_text()})"
                )
            if self.kind == "int" and int(value) != value:
                raise SettingError(
                    f"{who} must be an integer, got {value!r} (allowed: {self.range_text()})"
                )
            if not self.in_range(value):
                raise SettingError(
                    f"{who} = {value!r} out of range (allowed: {self.range_text()})"
                )
            return int(value) if self.kind == "int" else float(value)
        if self.kind == "bool":
            if not isinstance(value, bool):
                raise SettingError(f"{who} must be true or false, got {value!r}")
            return value
        if self.kind == "str":
            if not isinstance(value, str):
                raise SettingError(f"{who} must be a string, got {value!r}")
            if self.choices and value not in self.choices:
                raise SettingError(f"{who} {value!r} is not one of {', '.join(self.choices)}")
            return value
        items = tuple(value) if isinstance(value, (list, tuple)) else None
        if items is None or (self.length is not None and len(items) != self.length):
            n = f"{self.length} " if self.length is not None else ""
            raise SettingError(
                f"{who} must be a list of "
                f"{n}{'numbers' if self.kind == 'float_array' else 'strings'}, "
                f"got {value!r}"
            )
        if self.kind == "float_array":
            if not all(
                isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
                for v in items
            ):
                raise SettingError(f"{who} must hold finite numbers, got {value!r}")
            return tuple(float(v) for v in items)
        if not all(isinstance(v, str) for v in items):
            raise SettingError(f"{who} must hold strings, got {value!r}")
        return items

    # ------------------------------------------------------------------ files
    def present(self, reader: ConfigReader) -> bool:
        """True when a section (:class:`flight_sim.config.ConfigReader`) gives this setting."""
        return reader.has(self.key) or (self.scale != 1.0 and reader.has(self.name))

    def to_si(self, value: Any) -> Any:
        """A value in the file's units → SI (``math.radians`` for a degree key, as the loaders
        always did)."""
        return math.radians(value) if self.scale != 1.0 else value

    def from_si(self, value: Any) -> Any:
        """An SI value → the file's units."""
        return math.degrees(value) if self.scale != 1.0 else value

    def read(self, reader: ConfigReader, default: Any = _MISSING, si: bool = True) -> Any:
        """The value (SI; in the file's units with ``si=False``) from a YAML section; ``default``
        when absent (else "missing required key").

        Errors are :class:`flight_sim.config.ConfigError` naming the file, the key and the allowed
        range in the key's units."""
        key = self.key
        if not self.present(reader):
            if default is _MISSING:
                raise reader.error(key, "missing required key")
            return default
        if self.scale != 1.0 and not reader.has(key):
            key, scale = self.name, 1.0  # the radian form of a degree key
        else:
            scale = self.scale
        if self.kind == "float":
            lo, hi = self.bounds(scale)
            value = reader.number(
                key,
                min=lo,
                max=hi,
                min_exclusive=self.min_exclusive,
                max_exclusive=self.max_exclusive,
            )
            if si:
                return self.to_si(value) if scale != 1.0 else value
            return value if scale != 1.0 else self.from_si(value)
        if self.kind == "int":
            raw = reader.raw(key)
            if isinstance(raw, bool) or not isinstance(raw, int) or not self.in_range(raw):
                raise reader.error(
                    key, f"must be an integer, got {raw!r} (allowed: {self.range_text()})"
                )
            return raw
        try:
            return self.check(reader.raw(key))
        except SettingError as exc:
            raise reader.error(key, str(exc).split(" ", 1)[1]) from None

    # -------------------------------------------------------------- ROS parameters (no ROS import)
    def param_scale(self) -> float:
        return self.scale if self.param_in_file_units else 1.0

    def param_default(self) -> Any:
        """The ROS parameter's default: ``unset`` when the core has none, in the parameter's
        units."""
        if self.default is None or (isinstance(self.default, float) and math.isnan(self.default)):
            return self.unset
        if self.kind == "float":
            return (
                self.from_si(float(self.default))
                if self.param_in_file_units
                else float(self.default)
            )
        if self.kind in ("float_array", "str_array"):
            # ROS types a parameter by its default: an empty list has no element type, so "none" is
            # `unset`
            return (
                list(self.default) if len(self.default) or self.unset is None else list(self.unset)
            )
        return self.default

    def param_range(self) -> tuple[float, float] | tuple[int, int] | None:
        """``(lo, hi)`` for the ROS descriptor in the parameter's units (including ``unset``), or
        None when the range is open-ended or admits inf (ROS ranges cannot say so: the node checks
        those values through the core's :meth:`check`).  ROS ranges are inclusive: an exclusive
        bound is enforced by the core's check."""
        if (
            self.kind not in ("float", "int")
            or self.min is None
            or self.max is None
            or self.allow_inf
        ):
            return None
        lo_b, hi_b = self.bounds(self.param_scale())
        assert lo_b is not None and hi_b is not None  # both bounds were checked above
        lo, hi = lo_b, hi_b
        if isinstance(self.unset, (int, float)) and not isinstance(self.unset, bool):
            lo, hi = min(lo, self.unset), max(hi, self.unset)
        return (int(lo), int(hi)) if self.kind == "int" else (float(lo), float(hi))

    def param_doc(self) -> str:
        """The descriptor's one-line description: doc, unit and range (in the parameter's
        units)."""
        unit = self.file_unit if self.param_in_file_units else self.unit
        rng = self.range_text(self.param_scale())
        extra = f"; {self.unset!r} = not given" if self.unset is not None else ""
        return f"{self.doc} [{unit}]" + (f" (allowed: {rng}{extra})" if rng else "")

    def from_param(self, value: Any) -> Any:
        """A ROS parameter value → the core's SI value (None for ``unset``)."""
        if self.unset is not None and value == self.unset:
            return None
        if self.kind == "float" and self.param_in_file_units:
            return self.to_si(float(value))
        return value

    # ------------------------------------------------------------------ command line
    def requirement(self) -> str:
        """The range as words for a message (``> 0 and <= 2000``), in the file's units."""
        lo, hi = self.bounds(self.scale)
        parts = []
        if lo is not None:
            parts.append(f"{'>' if self.min_exclusive else '>='} {_g(lo)}")
        if hi is not None:
            parts.append(f"{'<' if self.max_exclusive else '<='} {_g(hi)}")
        return " and ".join(parts) or "finite"

    def add_argument(
        self,
        parser: argparse.ArgumentParser | argparse._ArgumentGroup,
        flag: str | None = None,
        *,
        help: str | None = None,
        **kwargs: Any,
    ) -> argparse.Action:
        """Add ``--<flag>`` (default: the file key with ``-``) to an argparse parser, in the file's
        units (degrees for a degree key), its help made from the declaration; the value is checked
        (and converted to SI) by :meth:`option_value`, so the tool reports a refusal its own
        way."""
        flag = flag or "--" + self.key.replace("_", "-")
        unit = f" [{self.file_unit}]" if self.file_unit != "-" else ""
        text = help or self.doc
        kwargs.setdefault("help", f"{text}{unit} (allowed: {self.range_text(self.scale)})")
        if self.kind in ("float", "int"):
            kwargs.setdefault("type", float if self.kind == "float" else int)
        elif self.choices:
            kwargs.setdefault("choices", self.choices)
        return parser.add_argument(flag, **kwargs)

    def option_value(self, value: Any, flag: str | None = None) -> Any:
        """A command-line value (file units) checked against the declaration and converted to SI;
        None stays None.  :class:`SettingError` ``<flag> must be > 0 and <= 2000 m/s, got -5.0`` on
        refusal."""
        if value is None:
            return None
        flag = flag or "--" + self.key.replace("_", "-")
        if self.kind in ("float", "int") and not (
            isinstance(value, (int, float)) and self.in_range(value, self.scale)
        ):
            unit = f" {self.file_unit}" if self.file_unit != "-" else ""
            raise SettingError(f"{flag} must be {self.requirement()}{unit}, got {value!r}")
        return self.to_si(value) if self.kind == "float" else value

    # ------------------------------------------------------------------ docs
    def markdown_row(self) -> str:
        if self.default is None:
            default = "—" if self.unset is None else f"not given ({self.unset!r})"
        elif isinstance(self.default, float):
            default = f"{self.from_si(self.default):.6g}"
        else:
            default = (
                repr(self.default) if not isinstance(self.default, str) else f"`{self.default}`"
            )
        ro = " (read-only)" if self.read_only else ""
        name = f"`{self.param}`" + (
            f" / `{self.key}`" if self.key != self.param.rsplit(".", 1)[-1] else ""
        )
        cells = (name, self.file_unit, self.range_text(self.scale), default, self.doc + ro)
        return "| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |"


@dataclass(frozen=True)
class SettingGroup:
    """The settings of one section (a gains-file section, a node's parameters, the simulator's).

    Parameters
    ----------
    name : str           title of the docs table (``gains: roll``)
    doc : str            one line
    settings : tuple of Setting
    param_prefix : str   prefix of the ROS parameter names (``roll.``, ``initial.``)
    params_in_file_units : bool  the ROS parameters use the file keys and units (degrees), not SI
                                 names
    """

    name: str
    doc: str
    settings: tuple[Setting, ...]
    param_prefix: str = ""
    params_in_file_units: bool = False

    def __post_init__(self) -> None:
        out = []
        for s in self.settings:
            base = s.key if self.params_in_file_units else s.name
            out.append(
                replace(
                    s,
                    param=self.param_prefix + base,
                    param_in_file_units=self.params_in_file_units,
                )
            )
        object.__setattr__(self, "settings", tuple(out))
        names = [s.name for s in out]
        if len(set(names)) != len(names):
            raise ValueError(f"group {self.name}: a setting is declared twice")

    def __iter__(self) -> Iterator[Setting]:
        return iter(self.settings)

    def __len__(self) -> int:
        return len(self.settings)

    def __getitem__(self, name: str) -> Setting:
        """The setting of core name, file key or parameter name ``name``."""
        for s in self.settings:
            if name in (s.name, s.key, s.param):
                return s
        raise KeyError(f"{self.name}: no setting {name!r}")

    def __contains__(self, name: object) -> bool:
        return any(name in (s.name, s.key, s.param) for s in self.settings)

    def check(self, obj: object, owner: str | None = None) -> None:
        """Check every declared field of a dataclass instance ``obj`` (:class:`SettingError` on
        refusal)."""
        owner = owner or type(obj).__name__
        for s in self.settings:
            if hasattr(obj, s.name):
                s.check(getattr(obj, s.name), owner)

    def read(self, reader: ConfigReader, names: Iterable[str] | None = None) -> dict[str, Any]:
        """``{name: SI value}`` of the settings a YAML section gives (absent ones left out; no
        finish)."""
        out = {}
        for s in self.settings:
            if (names is None or s.name in names) and s.present(reader):
                out[s.name] = s.read(reader)
        return out

    def markdown(self) -> str:
        lines = [
            f"### {self.name}",
            "",
            self.doc,
            "",
            "| name | unit | range | default | doc |",
            "|---|---|---|---|---|",
        ]
        return "\n".join(lines + [s.markdown_row() for s in self.settings]) + "\n"


def markdown(groups: Iterable[SettingGroup], title: str = "Settings") -> str:
    """The Markdown document of ``groups`` (one table per group)."""
    head = (
        f"# {title}\n\nGenerated by `python tools/settings_doc.py > docs/settings.md` from the "
        "declarations "
        "(each group's module is named in the tool); do not edit by hand: a test compares the "
        "two.  The name "
        "column gives the ROS parameter and, where it differs, the YAML key; unit, range and "
        "default are the "
        "YAML key's (degrees for keys ending in `_deg` / `_degps`; a ROS parameter named `_rad` "
        "takes "
        "radians).  Ranges in parentheses exclude the bound.\n"
    )
    return head + "".join("\n" + g.markdown() for g in groups)
